#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) for the scenario parser, the trajectory
# CSV reader and the CCSDS AEM/OEM readers into build-fuzz/, then runs each for FUZZ_SECONDS
# (default 40) from the seed corpus in fuzz/corpus/. Exit 0 only when all ran the whole time
# without a crash; prints one summary line. Crash inputs land in build-fuzz/artifacts/ (turn each into a regression test).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${FUZZ_BUILD_DIR:-$root/build-fuzz}
seconds=${FUZZ_SECONDS:-40}
cxx=${FUZZ_CXX:-clang++}
mkdir -p "$out/obj" "$out/artifacts"

# -g1: line tables only (crash reports keep file:line), as the sanitizer tree; about a tenth faster
# to compile than -g.
flags=(-std=c++20 -O1 -g1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=undefined -I"$root" -I"$root/include" $(pkg-config --cflags eigen3)
       -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1)
libs=(-ltomlplusplus -ldl)  # libdl: the engine loads control-law plug-ins
# Through ccache when installed, as the CMake trees (paths below the checkout hashed relative to
# it, so a fresh clone on a machine that fuzzed before recompiles nothing).
cc=("$cxx")
if command -v ccache >/dev/null; then cc=(env CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1 ccache "$cxx"); fi

# The sources of the libraries the targets link, marsadcs_process, marsadcs_engine and marsadcs_io
# (every .cpp of process/, engine/ (with its rooms) and io/, as their CMakeLists glob them), compiled
# once for all targets; an object is rebuilt when its source or any process/engine/io/include header
# is newer.
shopt -s globstar nullglob  # engine/ has rooms of its own (engine/actuators/, ...)
newest_header=$(ls -t "$root"/process/*.hpp "$root"/engine/**/*.hpp "$root"/io/*.hpp "$root"/include/marsadcs/*.h | head -1)
# Waits until fewer than N background jobs run (their statuses are read later, by pid).
wait_for_slot() { while (($(jobs -rp | wc -l) >= $1)); do wait -n || true; done; }
objs=()
compiles=()
for src in "$root"/process/*.cpp "$root"/engine/**/*.cpp "$root"/io/*.cpp; do
  rel=${src#"$root"/}
  obj="$out/obj/${rel//\//_}"; obj=${obj%.cpp}.o
  objs+=("$obj")
  [[ "$obj" -nt "$src" && "$obj" -nt "$newest_header" ]] && continue
  wait_for_slot 2
  "${cc[@]}" "${flags[@]}" -c "$src" -o "$obj" &
  compiles+=($!)
done
for pid in "${compiles[@]}"; do wait "$pid"; done  # set -e: a failed compile stops here
for t in scenario trajectory_csv ccsds; do
  "$cxx" "${flags[@]}" -fsanitize=fuzzer "$root/fuzz/fuzz_$t.cpp" "${objs[@]}" "${libs[@]}" \
    -o "$out/fuzz_$t"
done

# Run each target, FUZZ_JOBS (default 2: one per core) at a time: -max_total_time is wall time, and
# each target is one process, so running them side by side gives each the same CPU as running
# them in turn. The working corpus grows in build-fuzz, the seeds in the repo stay as they are.
fuzz_jobs=${FUZZ_JOBS:-2}
targets=(scenario:scenario:toml.dict trajectory_csv:csv:csv.dict ccsds:ccsds:ccsds.dict)
run_target() {  # NAME SEEDS DICT: exit status of the fuzzer
  local name=$1 seeds=$2 dict=$3 work="$out/corpus_$1"
  mkdir -p "$work"
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$out/fuzz_$name" "$work" "$root/fuzz/corpus/$seeds" -dict="$root/fuzz/$dict" \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$out/artifacts/${name}-" >"$out/fuzz_$name.log" 2>&1
}
pids=()
for t in "${targets[@]}"; do
  IFS=: read -r name seeds dict <<<"$t"
  wait_for_slot "$fuzz_jobs"
  run_target "$name" "$seeds" "$dict" &
  pids+=($!)
done
# In the targets' order, whatever order they end in.
summary=()
status=0
for k in "${!targets[@]}"; do
  name=${targets[$k]%%:*}
  log="$out/fuzz_$name.log"
  if wait "${pids[$k]}"; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    summary+=("$name ${seconds}s ${execs:-?} execs ok")
  else
    status=1
    summary+=("$name CRASH (see $log, artifacts in $out/artifacts)")
    tail -n 40 "$log" >&2
  fi
done
echo "fuzz: ${summary[0]}; ${summary[1]}; ${summary[2]}"
exit $status

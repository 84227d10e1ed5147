#!/usr/bin/env bash
# Benchmark of `mc` on MPI ranks (prints its figures; asserts nothing): the statistics part in
# runs/s for P = 1 and P = 2 ranks, REPEATS times each, alternating (the median is printed), the
# envelope reduction time, and the start-up cost of an MPI job (a 1-run campaign under
# `mpirun -n 2` against the same in one process). Run it on an otherwise idle machine:
#   scripts/bench_mpi.sh [RUNS] [REPEATS]        (default 6000 runs of paper_mc.toml, 3 repeats)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${MARSADCS_BIN:-$root/build/marsadcs}
runs=${1:-6000}
repeats=${2:-3}
campaign=$root/assets/scenarios/paper_mc.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # root in the container

median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

declare -A rate reduce
for ((k = 1; k <= repeats; ++k)); do
  for p in 1 2; do
    log=$tmp/p$p.log
    mpirun -n "$p" --oversubscribe "$bin" mc --scenario "$campaign" --runs "$runs" --worst 0 --out "$tmp/mc$p" >"$log" 2>&1
    rate[$p]+="$(sed -n 's/^statistics: .* (\([0-9.]*\) runs\/s.*/\1/p' "$log") "
    reduce[$p]+="$(sed -n 's/.*envelope reduced over .* in \([0-9.]*\) ms.*/\1/p' "$log") "
    rm -rf "$tmp/mc$p"
  done
done
r1=$(tr ' ' '\n' <<<"${rate[1]}" | grep . | median)
r2=$(tr ' ' '\n' <<<"${rate[2]}" | grep . | median)
echo "bench-mpi: $runs runs of paper_mc.toml, statistics part, median of $repeats"
echo "  P = 1: $r1 runs/s   (all: ${rate[1]})"
echo "  P = 2: $r2 runs/s   (all: ${rate[2]})"
awk -v a="$r1" -v b="$r2" 'BEGIN {printf "  speed-up P = 2 / P = 1: %.2fx (target 1.8x)\n", b / a}'
echo "  envelope reduction [ms]: P = 1: $(tr ' ' '\n' <<<"${reduce[1]}" | grep . | median), P = 2: $(tr ' ' '\n' <<<"${reduce[2]}" | grep . | median)"

# Start-up: wall time of a 1-run campaign (no worst runs), in one process and under mpirun -n 2.
wall() {
  local s e
  s=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  e=$(date +%s.%N)
  echo "$e - $s" | bc
}
one=$(for ((k = 0; k < repeats; ++k)); do wall "$bin" mc --scenario "$campaign" --runs 1 --worst 0 --out "$tmp/s1_$k"; done | median)
two=$(for ((k = 0; k < repeats; ++k)); do wall mpirun -n 2 "$bin" mc --scenario "$campaign" --runs 1 --worst 0 --out "$tmp/s2_$k"; done | median)
awk -v a="$one" -v b="$two" 'BEGIN {printf "  1-run campaign: %.2f s in one process, %.2f s under mpirun -n 2 (MPI start-up about %.2f s)\n", a, b, b - a}'

#!/usr/bin/env bash
# Runs the README's shell examples in order, as a new user would type them, in a scratch folder
# (build/, assets/, include/, examples/ and tests/ of this checkout linked into it), and checks
# that each exits as the README says: 0, or N where its comment says "exit N" (followed by ':'
# or ending the comment). Lines that cannot run here are skipped and listed: the set-up and test
# commands (they build and test this checkout), installs, and Slurm.
#   scripts/readme_examples.sh [SCRATCH]      (default: a temporary folder, removed on success)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ -x "$root/build/marsadcs" ] || { echo "readme_examples: build first (scripts/build.sh)" >&2; exit 2; }
if [ $# -ge 1 ]; then
  work=$1
  rm -rf "$work"
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
for d in build assets include examples tests; do ln -s "$root/$d" "$work/$d"; done
# As root in a container Open MPI wants these besides --allow-run-as-root for its helpers.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# The lines of every ```sh block, in order, with their README line numbers.
mapfile -t lines < <(awk '/^```sh$/ {f = 1; next} /^```/ {f = 0} f {print NR "\t" $0}' "$root/README.md")

start=$(date +%s)
ran=0
skipped=()
failed=0
cd "$work"
for entry in "${lines[@]}"; do
  n=${entry%%$'\t'*}
  line=${entry#*$'\t'}
  cmd=${line%%  #*}   # the comment starts after two spaces or more
  cmd=${cmd%% # *}
  cmd=$(printf '%s' "$cmd" | sed 's/[[:space:]]*$//')
  comment=""
  [ "$cmd" != "$line" ] && comment=${line#"$cmd"}
  case "$cmd" in
    "" | "#"*) continue ;;
    scripts/run.sh* | scripts/test.sh* | cmake\ * | srun\ *)
      skipped+=("README.md:$n: $cmd")
      continue ;;
  esac
  want=0
  if [[ "$comment" =~ exit\ ([0-9]+)(:|$) ]]; then want=${BASH_REMATCH[1]}; fi
  t0=$(date +%s)
  set +e
  bash -c "$cmd" >"$work/.out" 2>"$work/.err" </dev/null
  rc=$?
  set -e
  ran=$((ran + 1))
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL README.md:$n: exit $rc, the README says $want: $cmd" >&2
    tail -n 5 "$work/.err" >&2
    failed=$((failed + 1))
  else
    echo "ok   README.md:$n ($(( $(date +%s) - t0 )) s, exit $rc): $cmd"
  fi
done
for s in "${skipped[@]}"; do echo "skip $s"; done
echo "readme_examples: $ran commands run, $failed failed, ${#skipped[@]} skipped, $(( $(date +%s) - start )) s"
[ "$failed" -eq 0 ]

#!/usr/bin/env bash
# The README's test command (and all that .ci/run calls): set up, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
bash scripts/build.sh
echo "== unit, CLI, render, golden, report and browser tests (ctest)"
ctest --test-dir build --output-on-failure -j "$(nproc)"
echo "== Python module tests (pytest)"
PYTHONPATH=build/python /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python
echo "== the README's examples, in order, in a scratch folder"
bash scripts/readme_examples.sh
echo "== ASan + UBSan build and the engine, io, cli, render and plot tests under it"
bash scripts/sanitize.sh
# Fuzzing (bounded, FUZZ_SECONDS per target).
if [ -x fuzz/run.sh ]; then echo "== fuzzing"; bash fuzz/run.sh; fi
echo "== all tests passed in $(( $(date +%s) - start )) s"

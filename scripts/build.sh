#!/usr/bin/env bash
# Install missing packages, configure (Release) and build into build/. Reuses build/ if present.
# With arguments, builds only those targets (scripts/run.sh: `marsadcs`, the program and the
# libraries it links); without, the whole tree (the tests, the Python module, the examples).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
if [ $# -gt 0 ]; then
  targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  cmake --build build -j "$(nproc)" "${targets[@]}"
else
  cmake --build build -j "$(nproc)"
fi

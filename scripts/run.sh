#!/usr/bin/env bash
# The README's main job: set up, build, run every case of the built-in scenario into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh marsadcs   # only the program: the tests build the rest
./build/marsadcs run --out out "$@"
echo "report: $(pwd)/out/index.html"

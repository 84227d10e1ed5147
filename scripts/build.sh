#!/usr/bin/env bash
# Install missing packages, configure (Release) and build into build/. Reuses build/ if present.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"

#!/usr/bin/env bash
# Configures and builds the optimised build in build/ (program: build/mpspd).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
ninja -C build -j"$(nproc)" "$@"

#!/usr/bin/env bash
# Quick start, step 2: build everything and run the whole test suite through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
# Tests run two at a time, each with its own OpenMP threads: threads that spin while
# waiting would take the cores from the other test program.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 900 "$@"

#!/usr/bin/env bash
# Runs every validation suite (long: see each script for its cases and run times)
# and rewrites the tables and plots in docs/validation.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh mpspd
for suite in validation/run_mps.sh validation/run_pd.sh validation/run_coupling.sh; do
  if [ -f "$suite" ]; then
    echo "== $suite"
    bash "$suite"
  fi
done

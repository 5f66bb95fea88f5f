#!/usr/bin/env bash
# Quick start, step 1: install the packages, build, and run the default case.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh mpspd
case_file=cases/default.yaml
out=runs/default
./build/mpspd run "$case_file" -o "$out"
cat <<MSG

Done. The results of $case_file are in $out/:
  $out/*.pvd        ParaView series, one per body: paraview $out/*.pvd
                    (File > Open, pick the .pvd files, Apply; colour by 'pressure', 'velocity' or 'damage')
  $out/probes.csv   probe time series (first column time)
  $out/energy.csv   energy time series
  $out/summary.json particle counts, steps, wall time per phase, solver iterations
  $out/mpspd.log    the run's log
Plot the probes:  /usr/bin/python3 scripts/plot_csv.py $out/probes.csv
MSG

#!/bin/bash
# MPS speed benchmark (docs/performance.md, "MPS fluid"): SPHERIC-2 dam break at
# dp 0.04 m, dt 5e-4 s, 0.8 s of simulated time, on THREADS threads (default 2), no VTU
# output. Prints wall time, steps, particle-steps per second and the share of each phase.
#   bench/mps_dam_break.sh [BUILD_DIR] [extra mpspd options, e.g. --set fluid.ppe.preconditioner=ic]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}
shift $(( $# > 0 ? 1 : 0 ))
THREADS=${THREADS:-2}
OUT=${OUT:-$(mktemp -d /tmp/mps_bench.XXXXXX)}
# Passive waiting unless set (the figures of docs/performance.md); OMP_WAIT_POLICY=runtime leaves it
# unset, the OpenMP runtime's default (spin a while, then sleep), which a plain `mpspd run` gets.
if [ "${OMP_WAIT_POLICY:-}" = runtime ]; then unset OMP_WAIT_POLICY; else export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}; fi
"$BUILD/mpspd" run "$ROOT/cases/dam_break_obstacle.yaml" -o "$OUT" -j "$THREADS" --quiet \
  --set fluid.spacing=0.04 --set time.dt=5.0e-4 --set time.end=0.8 \
  --set output.interval=10 --set output.probe_interval=0.01 "$@"
/usr/bin/python3 - "$OUT/summary.json" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
wall, steps = s["wall_time_s"], s["steps"]
nf = s["bodies"]["fluid"]["particles"]
nw = s["bodies"]["walls"]["particles"]
ph = {k: v for k, v in s["phases_s"].items() if k.startswith("mps.")}
c = s["counters"]
print(f"wall time        {wall:.1f} s   ({s['threads']} threads, OMP_WAIT_POLICY {os.environ.get('OMP_WAIT_POLICY', 'unset')})")
print(f"steps            {steps}")
print(f"particles        {nf} fluid + {nw} wall")
print(f"particle-steps/s {nf * steps / wall:.3g} (fluid)")
print(f"PPE iterations   {c.get('mps.ppe_iterations', 0) / max(1, steps):.1f} a step, "
      f"{c.get('mps.ppe_unknowns', 0):.0f} unknowns at the end")
ppe = ph.get("mps.ppe_assemble", 0) + ph.get("mps.ppe_solve", 0)
print(f"PPE share        {100 * ppe / wall:.0f} % (assemble {100 * ph.get('mps.ppe_assemble', 0) / wall:.0f} %, "
      f"solve {100 * ph.get('mps.ppe_solve', 0) / wall:.0f} %)")
for k, v in sorted(ph.items(), key=lambda kv: -kv[1]):
    print(f"  {k:<20} {v:7.2f} s  {100 * v / wall:4.0f} %")
PY

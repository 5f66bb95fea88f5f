#!/usr/bin/env bash
# A run stopped half way and restarted from its checkpoint ends with results
# identical to an uninterrupted run (same thread count): the final VTU frames and
# probes.csv compare equal byte for byte. Run on small versions of real cases.
# usage: restart_identity.sh MPSPD SOURCE_DIR
set -u
mpspd=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

check_case() {  # check_case LABEL CASE END HALF [--set ...]
  local label=$1 case_file=$2 end=$3 half=$4
  shift 4
  local a=$tmp/$label-full b=$tmp/$label-split
  "$mpspd" run "$src/$case_file" -o "$a" -j 2 -q --set time.end="$end" "$@" || { echo "FAIL $label: full run"; fails=$((fails + 1)); return; }
  "$mpspd" run "$src/$case_file" -o "$b" -j 2 -q --set time.end="$half" "$@" || { echo "FAIL $label: first half"; fails=$((fails + 1)); return; }
  "$mpspd" run "$src/$case_file" -o "$b" -j 2 -q --set time.end="$end" "$@" --restart "$b/checkpoint.chk" || { echo "FAIL $label: restart"; fails=$((fails + 1)); return; }
  local bad=0
  for f in "$a"/vtu/*.vtu; do
    cmp -s "$f" "$b/vtu/$(basename "$f")" || { echo "  differs: vtu/$(basename "$f")"; bad=1; }
  done
  for f in probes.csv energy.csv; do
    cmp -s "$a/$f" "$b/$f" || { echo "  differs: $f"; bad=1; }
  done
  if [ $bad -eq 0 ]; then echo "ok   $label: restarted run identical ($(ls "$a"/vtu | wc -l) frames)"; else echo "FAIL $label"; fails=$((fails + 1)); fi
}

# Interrupted by SIGINT once the run is stepping, then restarted: identical whatever the
# step it stopped at (adaptive time steps included).
check_interrupt() {  # check_interrupt LABEL CASE [--set ...]
  local label=$1 case_file=$2
  shift 2
  local a=$tmp/$label-int-full b=$tmp/$label-int-split
  "$mpspd" run "$src/$case_file" -o "$a" -j 2 -q "$@" || { echo "FAIL $label: full run"; fails=$((fails + 1)); return; }
  "$mpspd" run "$src/$case_file" -o "$b" -j 2 -q "$@" &
  local pid=$!
  # Wait until it has written a few probe rows, then interrupt it.
  for _ in $(seq 1 600); do
    [ -f "$b/probes.csv" ] && [ "$(wc -l <"$b/probes.csv")" -gt 4 ] && break
    sleep 0.05
  done
  kill -INT $pid 2>/dev/null
  wait $pid
  local rc=$?
  if [ $rc -eq 0 ]; then
    echo "note $label: the run finished before the interrupt arrived; restart checked on the final checkpoint only"
  elif [ $rc -ne 130 ]; then
    echo "FAIL $label: interrupted run exited $rc (want 130)"; fails=$((fails + 1)); return
  fi
  "$mpspd" run "$src/$case_file" -o "$b" -j 2 -q "$@" --restart "$b/checkpoint.chk" || { echo "FAIL $label: restart"; fails=$((fails + 1)); return; }
  local bad=0
  # The results, not the checkpoint bytes: diagnostic counters (neighbour-list builds)
  # may count the extra rebuild a restart makes.
  for f in "$a"/vtu/*.vtu; do
    cmp -s "$f" "$b/vtu/$(basename "$f")" || { echo "  differs: vtu/$(basename "$f")"; bad=1; }
  done
  for f in probes.csv energy.csv; do cmp -s "$a/$f" "$b/$f" || { echo "  differs: $f"; bad=1; }; done
  if [ $bad -eq 0 ]; then echo "ok   $label: interrupted (exit $rc) and restarted run identical"; else echo "FAIL $label"; fails=$((fails + 1)); fi
}

# Stopped at an end time with a fixed step, restarted with a later end time.
check_case mps cases/hydrostatic_tank.yaml 0.04 0.02 --set output.interval=0.01 --set fluid.spacing=0.02 \
  --set time.dt_max=null --set time.dt=0.002
check_case pd cases/cantilever_plate.yaml 0.002 0.001 --set output.interval=0.0005 --set time.dt=2e-5
# Coupled, with a moving structure: the continuous run searches the wall-wall rows of the active
# wall particles only (the walls move), the restart all of them at its first list build; the
# rows found, and so the results, are the same.
check_case fsi cases/default.yaml 0.05 0.025 --set output.interval=0.0125
# The same past the fracture (damage from 0.1825 s): a restart with broken bonds keeps the saved
# ghost types, judges ghosts against the intact body's indicator and moves the structural
# particles by the restored displacement (before 2026-12-22 it put them back at their
# reference positions for the first fluid step).
# With Kelvin-Voigt bond dashpots: forces that depend on velocity saw the half-step velocities,
# so a restart keeps the checkpoint's acceleration instead of recomputing it (before 2026-12-22
# session 12 the restarted run parted from the continuous one at its first step).
check_case fsi_fracture cases/default.yaml 0.24 0.2 --set output.interval=0.02 \
  --set structures.0.kelvin_voigt_time=1e-5
# The two-level preconditioner keeping its coarse factor between builds (every 3rd step: the
# restart falls between two builds): the factor travels in the checkpoint.
check_case fsi_coarse_kept cases/default.yaml 0.05 0.025 --set output.interval=0.0125 \
  --set fluid.ppe.coarse_interval=3
check_interrupt mps cases/hydrostatic_tank.yaml --set fluid.spacing=0.02 --set time.end=0.2 \
  --set output.interval=0.1 --set output.probe_interval=0.004

if [ "$fails" -ne 0 ]; then echo "$fails restart checks failed"; exit 1; fi
echo "all restart checks passed"

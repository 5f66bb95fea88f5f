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

[ -f "$src/cases/hydrostatic_tank.yaml" ] && check_case mps cases/hydrostatic_tank.yaml 0.04 0.02 --set output.interval=0.01 --set fluid.spacing=0.02
[ -f "$src/cases/cantilever_plate.yaml" ] && check_case pd cases/cantilever_plate.yaml 0.002 0.001 --set output.interval=0.0005

if [ "$fails" -ne 0 ]; then echo "$fails restart checks failed"; exit 1; fi
echo "all restart checks passed"

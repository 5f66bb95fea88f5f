#!/bin/bash
# PD structure validation (docs/validation.md, section "PD structure"): runs the
# four structural cases of the paper and writes plots and a table.
#   validation/run_pd.sh [BUILD_DIR] [OUT_DIR] [CASE ...]
# CASE is any of: cantilever clamped_beam kalthoff_winkler kalthoff_winkler_bb ice_beam
# (default all). A case whose run already completed in OUT_DIR is not run again
# (FORCE=1 reruns it). Extra `mpspd run` options for every case: MPSPD_ARGS; for
# the ice beam alone: ICE_ARGS (e.g. the loading rate, see docs/validation.md).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}
OUT=${2:-$ROOT/runs/validation_pd}
shift $(( $# > 2 ? 2 : $# ))
CASES=${*:-cantilever clamped_beam kalthoff_winkler kalthoff_winkler_bb ice_beam}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
# Threads that sleep at barriers: on a shared machine spinning threads steal the cores.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
mkdir -p "$OUT"

run() {  # name case [options]
  local name=$1 case=$2
  shift 2
  if [ -z "${FORCE:-}" ] && grep -q '"status": "completed"' "$OUT/$name/summary.json" 2>/dev/null; then
    echo "== $name: reusing $OUT/$name"
    return
  fi
  echo "== $name: $BUILD/mpspd run $ROOT/cases/$case.yaml -o $OUT/$name $* ${MPSPD_ARGS:-}"
  # shellcheck disable=SC2086
  "$BUILD/mpspd" run "$ROOT/cases/$case.yaml" -o "$OUT/$name" --quiet "$@" ${MPSPD_ARGS:-}
}

for c in $CASES; do
  case $c in
    cantilever) run cantilever cantilever_plate ;;
    clamped_beam) run clamped_beam clamped_beam ;;
    kalthoff_winkler) run kalthoff_winkler kalthoff_winkler ;;
    kalthoff_winkler_bb) run kalthoff_winkler_bb kalthoff_winkler_bb ;;
    # shellcheck disable=SC2086
    ice_beam) run ice_beam ice_beam_3pb ${ICE_ARGS:-} ;;
    *) echo "unknown case '$c'" >&2; exit 1 ;;
  esac
done
/usr/bin/python3 "$ROOT/validation/pd/report.py" "$OUT"

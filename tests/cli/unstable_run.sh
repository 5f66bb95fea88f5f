#!/usr/bin/env bash
# A run that blows up stops with a message and keeps its last good state, even when the
# particles it throws out are removed (`escape: remove`) and so never trip the domain check.
# A 0.1 x 0.2 x 0.2 m column at dp 0.02 with dt 0.03 s (Courant number above 5 once it moves)
# throws water out within a few steps; the same case at dt 0.001 s runs through.
# usage: unstable_run.sh MPSPD SOURCE_DIR
set -u
mpspd=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/blow.yaml" <<'YAML'
name: blowup
domain: {min: [-0.1, -0.1, -0.1], max: [0.5, 0.3, 0.5]}
time: {end: 0.2, dt: 0.03}
output: {interval: 0.05}
fluid:
  spacing: 0.02
  regions: [{box: {min: [0, 0, 0], max: [0.1, 0.2, 0.2]}}]
  walls: [{tank: {min: [0, 0, 0], max: [0.4, 0.2, 0.4], open_top: true}, layers: 3}]
  escape: remove
YAML
fails=0
out=$("$mpspd" run "$tmp/blow.yaml" -o "$tmp/big" -j 1 --quiet 2>&1)
rc=$?
if [ "$rc" -eq 0 ] || ! grep -qF "the run went unstable" <<<"$out" || [ ! -s "$tmp/big/last_good.chk" ] ||
   ! grep -qF '"status": "failed"' "$tmp/big/summary.json"; then
  echo "FAIL large step: exit $rc, output:"; echo "$out" | sed 's/^/    /'; fails=$((fails + 1))
else
  echo "ok   large step stops: $(grep -o 'went unstable at t = [0-9.]* s' <<<"$out")"
fi
# The last good state (the last frame, at T) restarts: a smaller step continues from it, and a
# shorter frame interval takes effect at once (frames within (T, T + 0.05), the old interval).
T=$(grep -o 'the last good state (t = [0-9.e-]*' <<<"$out" | grep -o '[0-9.e-]*$')
out=$("$mpspd" run "$tmp/blow.yaml" -o "$tmp/big" -j 1 --quiet --set time.dt=0.001 --set output.interval=0.01 \
  --restart "$tmp/big/last_good.chk" 2>&1)
rc=$?
early=$(grep -o 'timestep="[^"]*"' "$tmp/big/fluid.pvd" | grep -o '[0-9.e-]*' |
  awk -v t="${T:-0}" '$1 > t + 1e-9 && $1 < t + 0.05 - 1e-9' | wc -l)
if [ "$rc" -ne 0 ] || [ -z "$T" ] || [ "$early" -lt 3 ]; then
  echo "FAIL restart from last_good.chk (t = $T) with dt 0.001: exit $rc, $early frames before t + 0.05:"
  grep -o 'timestep="[^"]*"' "$tmp/big/fluid.pvd" | tr '\n' ' '
  echo "$out" | sed 's/^/    /'; fails=$((fails + 1))
else
  echo "ok   restart from the last good state with a smaller step completes, frames every 0.01 s at once"
fi
out=$("$mpspd" run "$tmp/blow.yaml" -o "$tmp/small" -j 1 --quiet --set time.dt=0.001 2>&1)
rc=$?
if [ "$rc" -ne 0 ]; then
  echo "FAIL small step: exit $rc"; echo "$out" | sed 's/^/    /'; fails=$((fails + 1))
else
  echo "ok   small step runs through"
fi
exit $fails

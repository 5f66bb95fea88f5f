#!/usr/bin/env bash
# Bad input gives exit status 1 and a message naming the file, line and key.
# usage: bad_input.sh MPSPD SOURCE_DIR
set -u
mpspd=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

expect() {  # expect NAME EXIT_CODE PATTERN -- ARGS...
  local name=$1 code=$2 pattern=$3
  shift 4
  out=$("$mpspd" "$@" 2>&1)
  rc=$?
  if [ "$rc" -ne "$code" ] || ! grep -qF -- "$pattern" <<<"$out"; then
    echo "FAIL $name: exit $rc (want $code), output:"
    echo "$out" | sed 's/^/    /'
    echo "    (wanted to see: $pattern)"
    fails=$((fails + 1))
  else
    echo "ok   $name: $(head -1 <<<"$out")"
  fi
}

base='name: t
domain: {min: [0, 0, 0], max: [1, 1, 1]}
'
printf '%stime:\n  end: 1.0\n  dtt: 0.001\n' "$base" >"$tmp/misspelt.yaml"
expect misspelt-key 1 "misspelt.yaml:5: key 'time.dtt': unknown key (did you mean 'dt'?)" -- check "$tmp/misspelt.yaml"

printf '%stime:\n  end: soon\n' "$base" >"$tmp/type.yaml"
expect wrong-type 1 "type.yaml:4: key 'time.end': expected a number, got 'soon'" -- check "$tmp/type.yaml"

printf 'name: t\ntime: {end: 1}\n' >"$tmp/missing.yaml"
expect missing-key 1 "key 'domain': required key is missing" -- check "$tmp/missing.yaml"

printf '%stime: {end: 1, dt: -0.001}\n' "$base" >"$tmp/negative.yaml"
expect non-positive 1 "negative.yaml:3: key 'time.dt': must be positive" -- check "$tmp/negative.yaml"

: >"$tmp/empty.yaml"
expect empty-file 1 "empty.yaml: case file is empty" -- check "$tmp/empty.yaml"

expect no-file 1 "nothere.yaml: case file does not exist" -- check "$tmp/nothere.yaml"

printf '%stime: {end: 1}\nfoo: [1, 2\n' "$base" >"$tmp/syntax.yaml"
expect bad-yaml 1 "syntax.yaml:5: not valid YAML" -- check "$tmp/syntax.yaml"

printf '%stime: {end: 1}\n' "$base" >"$tmp/ok.yaml"
expect set-misspelt 1 "(--set time.ned): key 'time.ned': unknown key (did you mean 'end'?)" -- check "$tmp/ok.yaml" --set time.ned=2
expect set-type 1 "(--set time.end): key 'time.end': expected a number" -- check "$tmp/ok.yaml" --set time.end=abc
expect nothing 1 "nothing to simulate" -- check "$tmp/ok.yaml"
expect bad-option 1 "" -- run "$tmp/ok.yaml" --no-such-option
expect help 0 "Exit status" -- --help
expect version 0 "mpspd " -- --version

# In a module's section: a misspelt required key, a misspelt optional key, a non-positive spacing.
src=$2
sed 's/^  spacing: /  spacng: /' "$src/cases/hydrostatic_tank.yaml" >"$tmp/fluid_required.yaml"
expect module-required 1 "key 'fluid.spacing': required key is missing (found 'spacng' at" -- check "$tmp/fluid_required.yaml"
sed 's/^  density: /  densty: /' "$src/cases/hydrostatic_tank.yaml" >"$tmp/fluid_optional.yaml"
expect module-misspelt 1 "key 'fluid.densty': unknown key (did you mean 'density'?)" -- check "$tmp/fluid_optional.yaml"
expect module-spacing 1 "key 'fluid.spacing': must be positive" -- check "$src/cases/hydrostatic_tank.yaml" --set fluid.spacing=-0.01
sed 's/^\(  collision: {.*wall_distance: \)0.5}/\11.5}/' "$src/cases/dam_break_column.yaml" >"$tmp/wall_distance.yaml"
line=$(grep -n '^  collision: {' "$src/cases/dam_break_column.yaml" | cut -d: -f1)
expect collision-wall-distance 1 "wall_distance.yaml:$line: key 'fluid.collision.wall_distance': must lie in [0, 1) (in dp)" -- check "$tmp/wall_distance.yaml"
sed 's/coarse_interval: 4,/coarse_interval: 0,/' "$src/cases/dam_break_obstacle.yaml" >"$tmp/coarse_interval.yaml"
line=$(grep -n '^  ppe: {' "$src/cases/dam_break_obstacle.yaml" | cut -d: -f1)
expect coarse-interval 1 "coarse_interval.yaml:$line: key 'fluid.ppe.coarse_interval': must be at least 1" -- check "$tmp/coarse_interval.yaml"

if [ "$fails" -ne 0 ]; then
  echo "$fails checks failed"
  exit 1
fi
echo "all bad-input checks passed"

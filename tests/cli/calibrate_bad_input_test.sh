#!/usr/bin/env bash
# A bad calibration file gets the scenario-file treatment: one line on stderr naming the file,
# the key and the value, exit code 2, and nothing written (no --out folder).
# Usage: calibrate_bad_input_test.sh MICPDEM SOURCE_DIR
set -u
micpdem=$1
here=$2/tests/cli/calibration
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cp "$here/impact.toml" "$work/"
printf 'time_s,force_n\n0.045,-1\n0.046,-2\n' >"$work/curve.csv"
good='[calibration]
max_evaluations = 5
[[experiment]]
name = "impact"
scenario = "impact.toml"
[[parameter]]
name = "modulus"
keys = "material.grain.contact_modulus"
lower = 1e6
upper = 2e7
scale = "log"
[[target]]
feature = "final.kinetic_energy"
value = 3.5e-5
tolerance = 1e-6'
# case: sed expression applied to the good file | text the message must contain
cases=(
  's/^upper = 2e7/upper = 1e5/|upper'
  's/^scale = "log"/scale = "logarithmic"/|scale'
  's/^lower = 1e6/lower = -1/|lower'
  's/^tolerance = 1e-6/tolerance = 0/|tolerance'
  's/^max_evaluations = 5/max_evaluatons = 5/|max_evaluatons'
  's/^scenario = "impact.toml"/scenario = "missing.toml"/|missing.toml'
  's/^keys = .*/keys = "material.nosuch.contact_modulus"/|nosuch'
  's/^keys = .*/keys = "simulation.local_damping"/|local_damping'
  's/^value = .*//;s/^feature = .*/data = "nosuch.csv"\ncsv = "history.csv"\nx = "time"\ny = "floor_force_z"/|nosuch.csv'
  's/^max_evaluations = 5/max_evaluations = 5\nseeds = [1, 1]/|seeds'
  's/^feature = .*/at = 0.046/|csv'
)
for c in "${cases[@]}"; do
  expression=${c%%|*}
  expected=${c##*|}
  printf '%s\n' "$good" | sed "$expression" >"$work/bad.toml"
  "$micpdem" calibrate "$work/bad.toml" --out "$work/out" >"$work/stdout" 2>"$work/stderr"
  code=$?
  [ "$code" -eq 2 ] || fail "$expression: exit code $code, expected 2: $(cat "$work/stderr")"
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "$expression: not one line: $(cat "$work/stderr")"
  grep -q "bad.toml" "$work/stderr" || fail "$expression: file not named: $(cat "$work/stderr")"
  grep -q -- "$expected" "$work/stderr" || fail "$expression: '$expected' not named: $(cat "$work/stderr")"
  [ ! -e "$work/out" ] || fail "$expression: the output folder was created"
  echo "ok: $(cat "$work/stderr")"
done
# A base scenario with a [sweep]: refused, unless it sweeps the seed alone and seeds are given.
{ cat "$here/impact.toml"; printf '[sweep]\n"simulation.local_damping" = [0.1, 0.2]\n'; } \
    >"$work/impact_swept.toml"
{ cat "$here/impact.toml"; printf '[sweep]\n"simulation.seed" = [1, 2]\n'; } >"$work/impact_seeds.toml"
for swept in impact_swept impact_seeds; do
  printf '%s\n' "$good" | sed "s/impact.toml/$swept.toml/" >"$work/bad.toml"
  "$micpdem" calibrate "$work/bad.toml" --out "$work/out" >/dev/null 2>"$work/stderr"
  code=$?
  [ "$code" -eq 2 ] && grep -q "sweep" "$work/stderr" || fail "$swept: exit $code: $(cat "$work/stderr")"
  [ ! -e "$work/out" ] || fail "$swept: the output folder was created"
done
printf '%s\n' "$good" >"$work/good.toml"
"$micpdem" calibrate "$work/good.toml" --out "$work/out" --jobs 0 >/dev/null 2>"$work/stderr"
[ $? -eq 2 ] && grep -q -- "--jobs" "$work/stderr" || fail "--jobs 0 accepted"
[ ! -e "$work/out" ] || fail "--jobs 0: the output folder was created"
# A log written by another calibration is refused, and kept.
mkdir "$work/other"
printf '# other\nindex,phase,x,objective\n' >"$work/other/evaluations.csv"
"$micpdem" calibrate "$work/good.toml" --out "$work/other" >/dev/null 2>"$work/stderr"
[ $? -eq 2 ] && grep -q "written for other parameters" "$work/stderr" || fail "foreign log accepted: $(cat "$work/stderr")"
[ "$(ls "$work/other")" = "evaluations.csv" ] || fail "files added next to a foreign log"
echo "calibrate_bad_input_test: ok"

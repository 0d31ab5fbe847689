#!/usr/bin/env bash
# A malformed scenario must give a one-line error on stderr, a non-zero exit code, and write
# nothing: the --out folder must not be created, and an existing one must keep its files.
set -u
micpdem="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cat >"$work/bad.toml" <<'TOML'
[stop]
max_steps = 10
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
[[particles]]
type = "sphere"
center = [0, 0, 0]
radius = -0.001
material = "sand"
TOML
"$micpdem" run "$work/bad.toml" --out "$work/out" >"$work/stdout" 2>"$work/stderr"
code=$?
[ "$code" -ne 0 ] || fail "exit code 0 for a negative radius"
[ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "expected one line on stderr, got: $(cat "$work/stderr")"
grep -q "radius" "$work/stderr" || fail "message does not name the key: $(cat "$work/stderr")"
[ ! -e "$work/out" ] || fail "the output folder was created"

mkdir "$work/existing"
echo "previous" >"$work/existing/summary.json"
sed 's/radius = -0.001/radius = 0.001\nvelocty = [0, 0, 0]/' "$work/bad.toml" >"$work/unknown.toml"
"$micpdem" run "$work/unknown.toml" --out "$work/existing" >/dev/null 2>"$work/stderr" && fail "unknown key accepted"
grep -q "unknown key 'velocty'" "$work/stderr" || fail "unknown key not named: $(cat "$work/stderr")"
[ "$(cat "$work/existing/summary.json")" = "previous" ] || fail "an existing result was overwritten"
[ "$(ls "$work/existing" | wc -l)" -eq 1 ] || fail "files were added to the existing folder"
echo "bad_scenario_test: ok"

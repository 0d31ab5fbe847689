#!/usr/bin/env bash
# `--set KEY=VALUE` on run and check (docs/scenario-format.md): the value replaces the scenario's
# before it is validated; summary.json lists the overrides; a malformed or invalid override is one
# line, exit code 2, and nothing written.
# Usage: set_override_test.sh MICPDEM SCENARIO
set -u
micpdem="$1"
scenario="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

out=$("$micpdem" check "$scenario" --set material.grain.friction_angle_deg=20 \
      --set simulation.name=renamed 2>&1) || fail "check with valid overrides: $out"
grep -q "friction 20 deg" <<<"$out" || fail "check does not show the overridden friction: $out"
grep -q "name 'renamed'" <<<"$out" || fail "a bare word is not taken as a string: $out"
# A later --set of the same key wins.
out=$("$micpdem" check "$scenario" --set simulation.seed=3 --set simulation.seed=9 2>&1)
grep -q "seed 9" <<<"$out" || fail "the last --set does not win: $out"

"$micpdem" run "$scenario" --out "$work/run" --max-steps 2 -q --set simulation.seed=7 \
    --set material.grain.friction_angle_deg=25 >/dev/null 2>&1 || fail "run with --set failed"
python3 - "$work/run/summary.json" <<'PY' || fail "summary.json does not record the overrides"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["seed"] == 7, s["seed"]
assert s["overrides"] == ["simulation.seed=7", "material.grain.friction_angle_deg=25"], s["overrides"]
PY

for bad in "material.grain.friction_angle_deg" "=1" "material.nope.density=1" \
           "simulation.no_such_key=1" "material.grain.friction_angle_deg=95"; do
  err=$("$micpdem" run "$scenario" --out "$work/bad" --max-steps 2 --set "$bad" 2>&1 >/dev/null)
  code=$?
  [ "$code" = 2 ] || fail "--set $bad: exit code $code, expected 2"
  [ "$(wc -l <<<"$err")" = 1 ] || fail "--set $bad: error is not one line: $err"
  [ ! -e "$work/bad" ] || fail "--set $bad: wrote $work/bad"
done
echo "PASS"

#!/usr/bin/env bash
# Reproduction check (CTest label reproduction, not in the default run): the loose triaxial
# calibration sample (studies/thesis/triaxial) at the calibrated grain values of
# data/calibrated/triaxial_loose.toml, seed 1, must give the stored peak deviator, strain at peak
# and initial stiffness of studies/thesis/expected.csv to 1e-6 (a run is deterministic; a
# change means the physics or the build changed the result: say why, then store the new values).
# Usage: triaxial_loose_test.sh MICPDEM SOURCE_DIR
set -u
micpdem="$1"
src="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
value() { grep -E "^$1 = " "$src/data/calibrated/triaxial_loose.toml" | sed 's/.*= //'; }
phi=$(value friction_angle_deg); roll=$(value rolling_friction_coefficient); modulus=$(value contact_modulus)
[ -n "$phi" ] && [ -n "$roll" ] && [ -n "$modulus" ] || fail "calibrated values not found"
sed -e "s/^friction_angle_deg = .*/friction_angle_deg = $phi/" \
    -e "s/^contact_modulus = .*/contact_modulus = $modulus/" \
    -e "s/^rolling_stiffness_coefficient = \(.*\)/rolling_stiffness_coefficient = \1\nrolling_friction_coefficient = $roll/" \
    -e "s/^seed = .*/seed = 1/" \
    "$src/studies/thesis/triaxial/triaxial_loose_calibration_sample.toml" >"$work/scenario.toml"
grep -q "^rolling_friction_coefficient = $roll" "$work/scenario.toml" || fail "scenario not written"
"$micpdem" run "$work/scenario.toml" --out "$work/out" --quiet -j 2 >/dev/null 2>&1 || fail "run failed"
python3 "$(dirname "$0")/compare_expected.py" "$work/out/summary.json" \
  "$src/studies/thesis/expected.csv" triaxial_loose_sample || exit 1
echo "reproduction: loose triaxial sample matches the stored numbers"

#!/usr/bin/env bash
# Bonds and gravity (docs/bonds.md): the run compares every bond's strength with the weight it
# carries and warns when bonds are weaker than 3 x; [bonds] cohesion_scaling = "bond_number"
# multiplies the cohesions by the grain scale factor s, so every strength / weight ratio is s x
# that of "stress" (exactly, same packing), and needs [sample] scaling = "grain_size".
# Usage: bond_weight_test.sh MICPDEM DATA_DIR
set -u
micpdem="$1"
data="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

write_scenario() {  # $1 file, $2 cohesion_scaling, $3 scaling line
  cat >"$1" <<TOML
[simulation]
seed = 3
gravity = [0, 0, -9.81]
[stop]
max_steps = 2
[output]
particles_vtk = false
contacts_vtk = false
plots = false
[[material]]
name = "sand"
density = 2500.0
contact_modulus = 8e8
stiffness_ratio = 0.1
friction_angle_deg = 30
[sample]
material = "sand"
shape = "cylinder"
diameter = 0.05
height = 0.10
porosity = 0.40
$3
[sample.distribution]
type = "uniform"
min_diameter = 0.2e-3
max_diameter = 0.8e-3
[bonds]
cohesion_scaling = "$2"
interaction_distance_factor = 1.02
parameters = "table"
table = "$data/cementation_bond_params.csv"
[cementation]
model = "homogeneous"
level = 20
TOML
}
ratio() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['bonds']['weight_check'][sys.argv[2]])" "$@"; }

write_scenario "$work/stress.toml" stress $'scaling = "grain_size"\ngrains = 400'
write_scenario "$work/number.toml" bond_number $'scaling = "grain_size"\ngrains = 400'
"$micpdem" run "$work/stress.toml" --out "$work/stress" --max-steps 2 -j 1 --quiet 2>"$work/stress.err" \
  || fail "stress run failed: $(cat "$work/stress.err")"
grep -q "weaker than 3 x the weight they carry" "$work/stress.err" || fail "no weight warning"
"$micpdem" run "$work/number.toml" --out "$work/number" --max-steps 2 -j 1 --quiet 2>/dev/null \
  || fail "bond_number run failed"
s=$(python3 -c "import json; print(json.load(open('$work/stress/summary.json'))['sample']['grain_scale_factor'])")
for key in min_strength_to_carried_weight median_strength_to_carried_weight min_strength_to_grain_weight; do
  a=$(ratio "$work/stress/summary.json" $key)
  b=$(ratio "$work/number/summary.json" $key)
  python3 -c "import sys; a,b,s=map(float,sys.argv[1:]); sys.exit(0 if abs(b/a/s-1)<1e-9 else 1)" "$a" "$b" "$s" \
    || fail "$key: bond_number $b is not $s x stress $a"
done
# The study's 20 % bonds (C_s = 90 Pa) cannot carry a 100 mm column's weight: all weak.
python3 -c "import json,sys; w=json.load(open('$work/stress/summary.json'))['bonds']['weight_check']; sys.exit(0 if w['weaker_than_threshold']==w['bonds_checked']>0 else 1)" \
  || fail "expected every 20 % bond weak under the stress rule"

# [bonds] time_step = "auto": from bond creation on, time_step_safety x the smaller critical step.
sed 's/^\[bonds\]$/[bonds]\ntime_step = "auto"/' "$work/stress.toml" >"$work/auto.toml"
"$micpdem" run "$work/auto.toml" --out "$work/auto" --max-steps 2 -j 1 >"$work/auto.out" 2>/dev/null \
  || fail "time_step = auto run failed"
grep -q 'time_step = "auto"' "$work/auto.out" || fail "no auto time step line: $(cat "$work/auto.out")"
sed 's/^\[bonds\]$/[bonds]\ntime_step = "often"/' "$work/stress.toml" >"$work/auto_bad.toml"
"$micpdem" run "$work/auto_bad.toml" --out "$work/auto_bad" 2>"$work/auto_bad.err"
[ $? = 2 ] && grep -q "time_step" "$work/auto_bad.err" || fail "time_step = often not refused"

write_scenario "$work/bad.toml" bond_number ""
"$micpdem" run "$work/bad.toml" --out "$work/bad" --max-steps 2 2>"$work/bad.err"
rc=$?
[ "$rc" = 2 ] || fail "bond_number without grain_size scaling: exit $rc, expected 2"
[ "$(wc -l <"$work/bad.err")" = 1 ] || fail "expected one line: $(cat "$work/bad.err")"
grep -q "cohesion_scaling" "$work/bad.err" || fail "message does not name the key"
[ ! -e "$work/bad" ] || fail "bad input wrote $work/bad"
echo "bond weight check: ok (s = $s)"

#!/usr/bin/env bash
# [bonds.table_scale] (docs/scenario-format.md): multipliers on a level table's columns, as a
# calibration's best values are stored. A run with the multipliers gives the same bits as a run
# on a copy of the table with those columns multiplied, and [bonds.table_scale_exponent] the same
# bits as a copy whose rows are also multiplied by (level / 50 %)^p; a bad column, multiplier or
# exponent is one line, exit code 2, nothing written.
# Usage: table_scale_test.sh MICPDEM DATA_DIR
set -u
micpdem="$1"
data="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

write_scenario() {  # $1 file, $2 table, $3 extra [bonds] lines
  cat >"$1" <<TOML
[simulation]
seed = 5
gravity = [0, 0, -9.81]
[stop]
max_steps = 300
[output]
particles_vtk = false
contacts_vtk = false
plots = false
[[material]]
name = "sand"
density = 2500.0
contact_modulus = 8e7
stiffness_ratio = 0.3
friction_angle_deg = 30
[[particles]]
type = "lattice"
material = "sand"
lower = [-0.004, -0.004, 0.001]
upper = [0.004, 0.004, 0.012]
spacing = 0.0021
jitter = 0.00005
radius = 0.001
[[wall]]
name = "floor"
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "sand"
[bonds]
interaction_distance_factor = 1.1
parameters = "table"
table = "$2"
moment_breakage = true
time_step = "auto"
$3
[cementation]
model = "homogeneous"
level = 47
TOML
}
run_cases() {  # scenario names in $work: each runs into $work/NAME
  for c in "$@"; do
    "$micpdem" run "$work/$c.toml" --out "$work/$c" -q >/dev/null 2>"$work/$c.err" \
      || fail "$c run failed: $(cat "$work/$c.err")"
  done
}
hash() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['state_hash'])" "$1"; }

table="$data/unitcell_bond_params.csv"
python3 - "$table" "$work/scaled.csv" <<'PY'
import csv, sys
factors = {"normal_cohesion_pa": 0.5, "elastic_modulus_pa": 1e-3, "rolling_cohesion_pa": 2.0,
           "normal_stiffness_n_per_m": 1e-3, "shear_stiffness_n_per_m": 1e-3}
with open(sys.argv[1]) as f:
    lines = [l for l in f if not l.startswith("#")]
rows = list(csv.reader(lines))
header = rows[0]
out = [header]
for r in rows[1:]:
    out.append([repr(float(v) * factors[h]) if h in factors else v for h, v in zip(header, r)])
csv.writer(open(sys.argv[2], "w", newline="")).writerows(out)
PY
write_scenario "$work/by_scale.toml" "$table" $'[bonds.table_scale]\nnormal_cohesion_pa = 0.5\nelastic_modulus_pa = 1e-3\nrolling_cohesion_pa = 2.0'
write_scenario "$work/by_copy.toml" "$work/scaled.csv" ""
write_scenario "$work/plain.toml" "$table" ""
run_cases by_scale by_copy plain
[ "$(hash "$work/by_scale/summary.json")" = "$(hash "$work/by_copy/summary.json")" ] \
  || fail "table_scale and a scaled copy of the table differ"
[ "$(hash "$work/by_scale/summary.json")" != "$(hash "$work/plain/summary.json")" ] \
  || fail "table_scale has no effect"

# Level exponents: each row times (level / 50)^p, after the multipliers.
python3 - "$table" "$work/scaled_exp.csv" <<'PY'
import csv, sys
# The stiffness columns stay: their ratio, read as k_s / k_n, is then the same bits.
factors = {"normal_cohesion_pa": 0.5, "elastic_modulus_pa": 1e-3}
exponents = {"normal_cohesion_pa": -1.5, "elastic_modulus_pa": 0.7, "shear_cohesion_pa": 2.0}
with open(sys.argv[1]) as f:
    lines = [l for l in f if not l.startswith("#")]
rows = list(csv.reader(lines))
header = rows[0]
out = [header]
for r in rows[1:]:
    level = float(r[header.index("cementation_percent")])
    row = []
    for h, v in zip(header, r):
        if h in factors or h in exponents:
            x = float(v) * factors.get(h, 1.0)
            x *= (level / 50.0) ** exponents.get(h, 0.0)
            row.append(repr(x))
        else:
            row.append(v)
    out.append(row)
csv.writer(open(sys.argv[2], "w", newline="")).writerows(out)
PY
write_scenario "$work/by_exp.toml" "$table" $'[bonds.table_scale]\nnormal_cohesion_pa = 0.5\nelastic_modulus_pa = 1e-3\n[bonds.table_scale_exponent]\nnormal_cohesion_pa = -1.5\nelastic_modulus_pa = 0.7\nshear_cohesion_pa = 2.0'
write_scenario "$work/by_exp_copy.toml" "$work/scaled_exp.csv" ""
run_cases by_exp by_exp_copy
[ "$(hash "$work/by_exp/summary.json")" = "$(hash "$work/by_exp_copy/summary.json")" ] \
  || fail "table_scale_exponent and a level-scaled copy of the table differ"
[ "$(hash "$work/by_exp/summary.json")" != "$(hash "$work/by_scale/summary.json")" ] \
  || fail "table_scale_exponent has no effect"

for bad in $'[bonds.table_scale]\nnormal_cohesion = 0.5' $'[bonds.table_scale_exponent]\nnormal_cohesion_pa = 11' \
           $'[bonds.table_scale_exponent]\nnormal_cohesion = 1' $'[bonds.table_scale]\nnormal_cohesion_pa = 0' \
           $'[bonds.table_scale]\nnormal_cohesion_pa = "x"'; do
  write_scenario "$work/bad.toml" "$table" "$bad"
  err=$("$micpdem" run "$work/bad.toml" --out "$work/bad" 2>&1 >/dev/null)
  code=$?
  [ "$code" = 2 ] || fail "$bad: exit code $code"
  [ "$(wc -l <<<"$err")" = 1 ] && grep -q "table_scale" <<<"$err" || fail "$bad: $err"
  [ ! -e "$work/bad" ] || fail "$bad: wrote $work/bad"
done
# A column the table does not have (the study's table has no moment strengths).
write_scenario "$work/bad.toml" "$data/cementation_bond_params.csv" $'[bonds.table_scale]\nrolling_cohesion_pa = 2'
err=$("$micpdem" run "$work/bad.toml" --out "$work/bad" 2>&1 >/dev/null)
[ $? = 2 ] && grep -q "no such column" <<<"$err" || fail "missing column accepted: $err"
[ ! -e "$work/bad" ] || fail "missing column: wrote $work/bad"
# A level exponent on a table with a 0 % row (the study's table) has no value there.
write_scenario "$work/bad.toml" "$data/cementation_bond_params.csv" $'[bonds.table_scale_exponent]\nnormal_cohesion_pa = 0.5'
err=$("$micpdem" run "$work/bad.toml" --out "$work/bad" 2>&1 >/dev/null)
[ $? = 2 ] && [ "$(wc -l <<<"$err")" = 1 ] && grep -q "table_scale_exponent.*level > 0" <<<"$err" \
  || fail "exponent on a 0 % row accepted: $err"
[ ! -e "$work/bad" ] || fail "exponent on a 0 % row: wrote $work/bad"
# micpdem check finds the same errors in a scenario whose grains a [sample] packs (the packing,
# and so the build, waits for the run; the table does not).
sed -e 's/^max_steps = 300$/max_steps = 1/' "$work/bad.toml" | sed '/^\[\[particles\]\]/,/^radius = 0.001$/d' >"$work/sample_bad.toml"
cat >>"$work/sample_bad.toml" <<TOML
[sample]
material = "sand"
shape = "cylinder"
diameter = 0.02
height = 0.03
porosity = 0.42
grains = 200
scaling = "grain_size"
[sample.distribution]
type = "mono"
diameter = 0.002
TOML
err=$("$micpdem" check "$work/sample_bad.toml" 2>&1 >/dev/null)
[ $? = 2 ] && [ "$(wc -l <<<"$err")" = 1 ] && grep -q "table_scale_exponent.*level > 0" <<<"$err" \
  || fail "check with a [sample]: exponent on a 0 % row accepted: $err"
echo PASS

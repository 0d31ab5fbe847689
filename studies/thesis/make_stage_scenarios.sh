#!/usr/bin/env bash
# Writes the cemented stages' scenarios from the calibrated sets (docs/reproduction.md): the
# loose stage's grain parameters (data/calibrated/triaxial_loose.toml) and the cemented stage's
# multipliers on the unit cell's level table (cohesions, bond modulus, rolling limit) and their
# level exponents (cohesions, bond modulus: each row times (level / 50 %)^p). Run again when a
# calibration changes; the files name the values they were written with.
#   studies/thesis/make_stage_scenarios.sh FRICTION_DEG ROLLING_FRICTION CONTACT_MODULUS \
#       [COHESION_MULTIPLIER MODULUS_MULTIPLIER ROLLING_LIMIT_MULTIPLIER \
#        [COHESION_LEVEL_EXPONENT MODULUS_LEVEL_EXPONENT [STRENGTH_WEIBULL_MODULUS \
#         [UCS_COHESION_FACTOR UCS_COHESION_LEVEL_EXPONENT UCS_MODULUS_FACTOR]]]]
# STRENGTH_WEIBULL_MODULUS > 0 spreads the bond strengths ([bonds] strength_weibull_modulus); 0 or
# absent: no spread. The three UCS numbers (ucs/ucs_calibration.toml) act on the UCS template,
# stage and level sweep only: the cohesions and the bond modulus times the factors, the cohesions'
# level exponent replaced; absent: the UCS files have the triaxial numbers.
# Writes:
#   triaxial/cemented/triaxial_{20,35,55,70,88}.toml  the cemented calibration samples (3 000
#       grains, no multipliers: triaxial_cemented_calibration.toml varies them)
#   triaxial/cemented_ductile/triaxial_{20,35,55,70,88}.toml  the same with fragile = false
#       (triaxial_cemented_ductile_calibration.toml)
#   predict/triaxial.toml, predict/ucs.toml  one template per test, at the given multipliers;
#       inputs cementation.level and triaxial.confining_pressure (micpdem run --set)
#   predict/ucs_levels.toml, predict/ucs_levels_tables.toml  peak vs level sweeps (the template;
#       both level tables as published)
#   ucs/cemented/ucs_{20,35,70}.toml  the UCS calibration's samples (ucs/ucs_calibration.toml)
#   ucs/ucs_stage.toml  the UCS stage: the template at 20, 35, 70 % x 3 seeds (micpdem sweep)
#   triaxial/triaxial_cemented_stage.toml  the triaxial stage: the template at the five cemented
#       levels x 3 seeds (micpdem sweep)
#   triaxial/triaxial_cemented_full.toml  the same on the 10 000-grain sample at 20, 55, 88 %
set -euo pipefail
if [ $# != 3 ] && [ $# != 6 ] && [ $# != 8 ] && [ $# != 9 ] && [ $# != 12 ]; then
  echo "usage: $0 FRICTION_DEG ROLLING_FRICTION CONTACT_MODULUS [COHESION_MULT MODULUS_MULT ROLLING_LIMIT_MULT [COHESION_EXP MODULUS_EXP [STRENGTH_WEIBULL_MODULUS [UCS_COHESION_FACTOR UCS_COHESION_EXP UCS_MODULUS_FACTOR]]]]" >&2
  exit 2
fi
# require CONDITION TEXT VALUE...: every VALUE is a finite number x for which CONDITION holds;
# TEXT says which (the error names it).
require() {
  local condition=$1 text=$2 v
  shift 2
  for v in "$@"; do
    python3 -c "import math,sys; x=float(sys.argv[1]); sys.exit(0 if math.isfinite(x) and ($condition) else 1)" "$v" 2>/dev/null \
      || { echo "error: '$v' is not $text" >&2; exit 2; }
  done
}
require "x > 0" "a number > 0" "${@:1:6}"
require "abs(x) <= 10" "a level exponent from -10 to 10" "${@:7:2}"
require "x >= 0" "a strength Weibull modulus >= 0" "${@:9:1}"
require "x > 0" "a UCS factor > 0" "${@:10:1}" "${@:12:1}"
require "abs(x) <= 10" "a UCS level exponent from -10 to 10" "${@:11:1}"
friction=$1 rolling=$2 modulus=$3
cohesion_mult=${4:-} modulus_mult=${5:-} rolling_mult=${6:-}
cohesion_exp=${7:-0} modulus_exp=${8:-0} weibull=${9:-0}
# The UCS files' numbers: the triaxial ones, or those times the UCS refit's factors.
ucs_cohesion_mult=$cohesion_mult ucs_cohesion_exp=$cohesion_exp ucs_modulus_mult=$modulus_mult
if [ $# = 12 ]; then
  product() { python3 -c "import sys; print(f'{float(sys.argv[1]) * float(sys.argv[2]):.4g}')" "$1" "$2"; }
  ucs_cohesion_mult=$(product "$cohesion_mult" "${10}")
  ucs_cohesion_exp=${11}
  ucs_modulus_mult=$(product "$modulus_mult" "${12}")
fi
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$here/triaxial/cemented" "$here/triaxial/cemented_ductile" "$here/predict" "$here/ucs"

simulation_block() {  # $1 name
  cat <<TOML
[simulation]
name = "$1"
seed = 1
gravity = [0, 0, -9.81]
local_damping = 0.4
time_step_safety = 0.5

TOML
}

output_block() {
  cat <<TOML
[output]
history_interval = 1000
snapshot_interval = 0

TOML
}

triaxial_block() {  # $1 a comment after max_axial_strain
  cat <<TOML
[triaxial]
top = "top"
bottom = "bottom"
remove_at_start = ["mould"]
confining_pressure = 1e5
pressure_ramp_time = 0.01
strain_rate = 1.0
max_axial_strain = 0.20$1
stop_after_drop = 0.3
record_interval = 200
TOML
}

# The grains and the sample of the triaxial stage (thesis section 4.3: 50 x 100 mm, 0.2-0.8 mm).
grains_block() {  # $1 grains
  cat <<TOML
[[material]]
name = "sand"
density = 2500.0
contact_modulus = $modulus
stiffness_ratio = 0.1
friction_angle_deg = $friction
rolling_stiffness_coefficient = 0.6
rolling_friction_coefficient = $rolling

[sample]
material = "sand"
shape = "cylinder"
diameter = 0.05
height = 0.10
porosity = 0.40
scaling = "grain_size"
grains = $1

[sample.distribution]
type = "uniform"
min_diameter = 0.2e-3
max_diameter = 0.8e-3
TOML
}

# $1: the folder depth below studies/thesis (relative path to data/).
bonds_block() {
  cat <<TOML
[bonds]
create_at_time = 0.0
time_step = "auto"                 # the bonds are stiffer than the grains: their step
interaction_distance_factor = 1.02
reference = "stress_free"
parameters = "table"
table = "$1/data/unitcell_bond_params.csv"
friction = "friction_angle"
moment_breakage = true
TOML
  if [ -n "$cohesion_mult" ] && [ "$weibull" != "0" ]; then
    echo "strength_weibull_modulus = $weibull     # the cemented stage's spread of bond strengths"
  fi
  if [ -n "$cohesion_mult" ]; then
    cat <<TOML

[bonds.table_scale]                # the cemented stage's multipliers
normal_cohesion_pa = $cohesion_mult
shear_cohesion_pa = $cohesion_mult
rolling_cohesion_pa = $cohesion_mult
twist_cohesion_pa = $cohesion_mult
elastic_modulus_pa = $modulus_mult
rolling_resistance_coeff = $rolling_mult

[bonds.table_scale_exponent]       # times (level / 50 %)^p on every row
normal_cohesion_pa = $cohesion_exp
shear_cohesion_pa = $cohesion_exp
rolling_cohesion_pa = $cohesion_exp
twist_cohesion_pa = $cohesion_exp
elastic_modulus_pa = $modulus_exp
TOML
  fi
}

written="Written by make_stage_scenarios.sh $*."
samples_written="Written by make_stage_scenarios.sh $1 $2 $3."  # the multipliers do not enter
for level in 20 35 55 70 88; do
  {
    cat <<TOML
# Cemented sand ($level %) in triaxial compression at 100 kPa: a calibration sample of the study's
# triaxial stage (docs/reproduction.md). The loose calibration sample (3 000 grains, 50 x 100 mm,
# 40 % porosity) with the loose stage's calibrated grain parameters, bonded where grains touch
# (homogeneous level $level %) with the unit cell's level table; the calibration
# (triaxial_cemented_calibration.toml) multiplies the table's cohesions and modulus.
# $samples_written
TOML
    simulation_block "triaxial-cemented-$level"
    output_block
    grains_block 3000
    echo
    cohesion_mult="" bonds_block "../../../.."
    cat <<TOML

[cementation]
model = "homogeneous"
level = $level

TOML
    triaxial_block "   # the measured peaks of 35-88 % lie at 15-19 % strain"
  } >"$here/triaxial/cemented/triaxial_$level.toml"
  # The same sample with ductile bonds (triaxial_cemented_ductile_calibration.toml).
  sed -e '0,/^\[bonds\]$/s//[bonds]\nfragile = false                    # ductile bonds (docs\/bonds.md)/' \
    -e 's/^name = "triaxial-cemented-/name = "triaxial-cemented-ductile-/' \
    -e '1,/^\[simulation\]/s/^# Cemented sand (\(.*\) %) in triaxial/# Cemented sand (\1 %), ductile bonds, in triaxial/' \
    "$here/triaxial/cemented/triaxial_$level.toml" >"$here/triaxial/cemented_ductile/triaxial_$level.toml"
done

if [ -z "$cohesion_mult" ]; then
  echo "wrote $here/triaxial/cemented/triaxial_{20,35,55,70,88}.toml (no multipliers given: no templates)"
  exit 0
fi

{
  cat <<TOML
# Prediction template: cemented sand in triaxial compression (docs/reproduction.md, "Predictions").
# Inputs (set them on the command line; the values below are the defaults):
#   cementation.level            0-100 % (the unit cell's level table, interpolated)
#   triaxial.confining_pressure  Pa
#   simulation.seed              the sample; run 3 seeds for a mean and a scatter
#   micpdem run studies/thesis/predict/triaxial.toml --out DIR --set cementation.level=50 --set triaxial.confining_pressure=3e5
# Grains from the loose stage; cohesions x $cohesion_mult (level exponent $cohesion_exp), bond modulus
# x $modulus_mult (level exponent $modulus_exp), rolling limit x $rolling_mult on the unit cell's table
# ([bonds.table_scale], [bonds.table_scale_exponent]; where they come from and how well they match:
# docs/reproduction.md). 3 000 grains of 0.2-0.8 mm scaled to the 50 x 100 mm column.
# $written
TOML
  simulation_block "predict-triaxial"
  output_block
  grains_block 3000
  echo
  bonds_block "../../.."
  cat <<TOML

[cementation]
model = "homogeneous"
level = 50

TOML
  triaxial_block ""
  cat <<TOML

[damage]
levels = [0.1, 0.2, 0.5, 0.75, 1.0]
TOML
} >"$here/predict/triaxial.toml"

# The triaxial stage: the template at every measured cemented level, three seeds.
{
  cat <<TOML
# Stage 2 of the study, cemented (docs/reproduction.md): triaxial at 100 kPa at the five measured
# cemented levels (thesis Table 4.3) with the cemented calibration's numbers, three seeds each.
# The same scenario as predict/triaxial.toml, swept.
#   micpdem sweep studies/thesis/triaxial/triaxial_cemented_stage.toml --out DIR --jobs 2
# $written
TOML
  sed -e '/^#/d' -e 's/^name = "predict-triaxial"/name = "thesis-triaxial-cemented"/' \
    "$here/predict/triaxial.toml"
  cat <<TOML

[sweep]
"cementation.level" = [20, 35, 55, 70, 88]
"simulation.seed" = [1, 2, 3]
TOML
} >"$here/triaxial/triaxial_cemented_stage.toml"

# The full-size check: the template on the study's 10 000-grain sample at the calibrated levels.
{
  cat <<TOML
# Stage 2 of the study, cemented, on the full sample (docs/reproduction.md): the stage's scenario
# on 10 000 grains instead of the calibration's 3 000, at the three calibrated levels, three seeds:
# do the calibrated curves hold at full size (peak within 5 % of the calibration size)?
#   micpdem sweep studies/thesis/triaxial/triaxial_cemented_full.toml --out DIR --jobs 2
# $written
TOML
  sed -e '/^#/d' -e 's/^name = "predict-triaxial"/name = "thesis-triaxial-cemented-full"/' \
    -e 's/^grains = 3000$/grains = 10000/' "$here/predict/triaxial.toml"
  cat <<TOML

[sweep]
"cementation.level" = [20, 55, 88]
"simulation.seed" = [1, 2, 3]
TOML
} >"$here/triaxial/triaxial_cemented_full.toml"

ucs_body() {  # $1 the path from the file's folder to the project root, $2 the level, $3 "ucs": the UCS numbers
  output_block
  grains_block 3000
  echo
  if [ "${3:-}" = ucs ]; then
    cohesion_mult=$ucs_cohesion_mult cohesion_exp=$ucs_cohesion_exp modulus_mult=$ucs_modulus_mult bonds_block "$1"
  else
    bonds_block "$1"
  fi
  cat <<TOML

[cementation]
model = "homogeneous"
level = $2

# Capped ends (thesis section 5.2.4): flat rigid platens on the column's ends; no membrane.
[compression]
top = "top"
bottom = "bottom"
remove_at_start = ["mould"]
strain_rate = 1.0
max_axial_strain = 0.20        # the measured peaks lie at 7.5-12 % strain
stop_after_drop = 0.3
peak = "quasi_static"          # seating and dynamic bursts left out (docs/ucs.md)
record_interval = 200

[damage]
levels = [0.1, 0.2, 0.5, 0.75, 1.0]
TOML
}

{
  cat <<TOML
# Prediction template: cemented sand in unconfined compression (docs/reproduction.md,
# "Predictions"). The triaxial stage's sample and grains, with platens only; the bonds: cohesions
# x $ucs_cohesion_mult (level exponent $ucs_cohesion_exp), bond modulus x $ucs_modulus_mult (level exponent $modulus_exp) on
# the unit cell's table. Inputs (the values below are the defaults):
#   cementation.level  0-100 % (the unit cell's level table, interpolated)
#   simulation.seed    the sample; run 3 seeds for a mean and a scatter
#   micpdem run studies/thesis/predict/ucs.toml --out DIR --set cementation.level=60
# $written
TOML
  simulation_block "predict-ucs"
  ucs_body "../../.." 50 ucs
} >"$here/predict/ucs.toml"

# Peak vs level (docs/reproduction.md, "Predictions"): the UCS template from 0 to 100 %, and the
# same with each level table as published (no multipliers): the unit cell's and the study's.
{
  cat <<TOML
# Peak vs level: the UCS template (predict/ucs.toml) at levels 0-100 %, seed 1.
#   micpdem sweep studies/thesis/predict/ucs_levels.toml --out DIR --jobs 2
# $written
TOML
  sed -e '/^#/d' -e 's/^name = "predict-ucs"/name = "ucs-levels"/' "$here/predict/ucs.toml"
  cat <<TOML

[sweep]
"cementation.level" = [0, 10, 20, 35, 50, 55, 70, 88, 100]
TOML
} >"$here/predict/ucs_levels.toml"
{
  cat <<TOML
# Peak vs level for both level tables as published, without the calibrated multipliers: the unit
# cell's (data/unitcell_bond_params.csv) and the study's Table 4.5
# (data/cementation_bond_params.csv), on the UCS template's sample and grains, seed 1.
#   micpdem sweep studies/thesis/predict/ucs_levels_tables.toml --out DIR --jobs 2
# $samples_written
TOML
  sed -e '/^#/d' -e '/^strength_weibull_modulus/d' -e 's/^name = "predict-ucs"/name = "ucs-levels-tables"/' \
    -e '/^\[bonds.table_scale\]/,/^$/d' -e '/^\[bonds.table_scale_exponent\]/,/^$/d' \
    "$here/predict/ucs.toml"
  cat <<TOML

[sweep]
"bonds.table" = ["../../../data/unitcell_bond_params.csv", "../../../data/cementation_bond_params.csv"]
"cementation.level" = [0, 10, 20, 35, 50, 55, 70, 88, 100]
TOML
} >"$here/predict/ucs_levels_tables.toml"

# The UCS calibration's samples (ucs/ucs_calibration.toml): the template at each measured level.
mkdir -p "$here/ucs/cemented"
for level in 20 35 70; do
  {
    cat <<TOML
# Cemented sand ($level %) in unconfined compression: a sample of the UCS calibration
# (ucs/ucs_calibration.toml), the prediction template predict/ucs.toml at $level %.
# $written
TOML
    simulation_block "ucs-cemented-$level"
    ucs_body "../../../.." "$level"
  } >"$here/ucs/cemented/ucs_$level.toml"
done

{
  cat <<TOML
# Stage 3 of the study (docs/reproduction.md): UCS at the three measured levels (thesis Table 5.2:
# 20, 35, 70 %) with the UCS numbers (cohesions x $ucs_cohesion_mult, level exponent $ucs_cohesion_exp;
# bond modulus x $ucs_modulus_mult), three seeds each. The same scenario as predict/ucs.toml, swept.
#   micpdem sweep studies/thesis/ucs/ucs_stage.toml --out DIR/ucs --jobs 2
# $written
TOML
  simulation_block "thesis-ucs"
  ucs_body "../../.." 50 ucs
  cat <<TOML

[sweep]
"cementation.level" = [20, 35, 70]
"simulation.seed" = [1, 2, 3]
TOML
} >"$here/ucs/ucs_stage.toml"
echo "wrote $here/triaxial/cemented/triaxial_{20,35,55,70,88}.toml, $here/predict/{triaxial,ucs}.toml, $here/ucs/ucs_stage.toml, $here/ucs/cemented/ucs_{20,35,70}.toml, $here/predict/ucs_levels{,_tables}.toml, $here/triaxial/triaxial_cemented_stage.toml, $here/triaxial/triaxial_cemented_full.toml"

#!/usr/bin/env bash
# Writes the cemented calibration samples (cemented/triaxial_LEVEL.toml) from the loose stage's
# calibrated grain parameters: friction angle, rolling friction, contact modulus (arguments, as in
# data/calibrated/triaxial_loose.toml). Run again when the loose calibration changes.
#   studies/thesis/triaxial/make_cemented_samples.sh FRICTION_DEG ROLLING_FRICTION CONTACT_MODULUS
set -euo pipefail
[ $# = 3 ] || { echo "usage: $0 FRICTION_DEG ROLLING_FRICTION CONTACT_MODULUS" >&2; exit 2; }
here="$(cd "$(dirname "$0")" && pwd)"
for level in 20 35 55 70 88; do
  cat >"$here/cemented/triaxial_$level.toml" <<TOML
# Cemented sand ($level %) in triaxial compression at 100 kPa: a calibration sample of the study's
# triaxial stage (docs/reproduction.md). The loose calibration sample (3 000 grains, 50 x 100 mm,
# 40 % porosity) with the loose stage's calibrated grain parameters, bonded where grains touch
# (homogeneous level $level %) with the unit cell's level table; the calibration
# (triaxial_cemented_calibration.toml) multiplies the table's cohesions, modulus and rolling limit.
# Written by make_cemented_samples.sh $1 $2 $3.
[simulation]
name = "triaxial-cemented-$level"
seed = 1
gravity = [0, 0, -9.81]
local_damping = 0.4
time_step_safety = 0.5

[output]
history_interval = 1000
snapshot_interval = 0

[[material]]
name = "sand"
density = 2500.0
contact_modulus = $3
stiffness_ratio = 0.1
friction_angle_deg = $1
rolling_stiffness_coefficient = 0.6
rolling_friction_coefficient = $2

[sample]
material = "sand"
shape = "cylinder"
diameter = 0.05
height = 0.10
porosity = 0.40
scaling = "grain_size"
grains = 3000

[sample.distribution]
type = "uniform"
min_diameter = 0.2e-3
max_diameter = 0.8e-3

[bonds]
create_at_time = 0.0
time_step = "auto"                 # the bonds are stiffer than the grains: their step
interaction_distance_factor = 1.02
reference = "stress_free"
parameters = "table"
table = "../../../../data/unitcell_bond_params.csv"
friction = "friction_angle"
moment_breakage = true

[cementation]
model = "homogeneous"
level = $level

[triaxial]
top = "top"
bottom = "bottom"
remove_at_start = ["mould"]
confining_pressure = 1e5
pressure_ramp_time = 0.01
strain_rate = 1.0
max_axial_strain = 0.20   # the measured peaks of 35-88 % lie at 15-19 % strain
stop_after_drop = 0.3
record_interval = 200
TOML
done
echo "wrote $here/cemented/triaxial_{20,35,55,70,88}.toml"

#!/usr/bin/env bash
# Bond moments in the outputs: history.csv has the force and torque of the (fixed) spheres and
# they balance the bond's bending moment; bonds_*.vtu carry bending and twist moments; cracks.csv
# gives the moment at a moment break.
# Usage: bond_outputs_test.sh MICPDEM SCENARIO
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2" --out "$work/out" --threads 1 --quiet >"$work/log" 2>&1 || { cat "$work/log"; exit 1; }
python3 - "$work/out" <<'PY'
import csv, glob, math, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
for key in ["particle_0_torque_z [N m]", "particle_1_torque_z [N m]", "particle_1_force_x [N]"]:
    assert key in rows[0], f"history.csv lacks {key}"
cracks = list(csv.DictReader(open(os.path.join(out, "cracks.csv"))))
assert len(cracks) == 1 and cracks[0]["mode"] == "moment", cracks
m_break = float(cracks[0]["bending_moment [N m]"])
strength = 0.25 * 1e6 * 1e-9
assert abs(m_break - strength) < 1e-3 * strength, (m_break, strength)
assert float(cracks[0]["twist_moment [N m]"]) == 0.0
t_break = float(cracks[0]["time [s]"])
before = [r for r in rows if 0 < float(r["time [s]"]) < t_break and float(r["intact_bonds [-]"]) == 1]
assert len(before) > 10
last = before[-1]
f = lambda k: float(last[k])
d, r, u = 0.00199, 0.001, 1e-5
t0, t1, fy1 = f("particle_0_torque_z [N m]"), f("particle_1_torque_z [N m]"), f("particle_1_force_y [N]")
# Balance of the pair about sphere 0's centre: t0 + t1 + d F_y1 = 0.
assert abs(t0 + t1 + d * fy1) < 1e-9 * abs(t1), (t0, t1, fy1)
# The bond's bending moment on sphere 1 (t1 less the lever of the shear force) is k_r theta(t),
# theta of the prescribed spin: 0 -> 10 rad/s over the first 1e-4 s, then constant.
k_r = 2 * 0.3 * 1e5 * 1e-6
theta = 10 * (float(last["step"]) * 1e-7 - 0.5e-4)
moment = -(t1 + (r - 0.5 * u) * fy1)
assert abs(moment - k_r * theta) < 2e-3 * k_r * theta, (moment, k_r * theta)
vtus = sorted(glob.glob(os.path.join(out, "bonds_*.vtu")))
assert vtus, "no bonds snapshots"
text = open(vtus[0]).read()
for name in ["bending_moment", "twist_moment", "moment_plastic_1bending_2twist"]:
    assert f'Name="{name}"' in text, name
print("bond_outputs_test: ok", m_break, moment, k_r * theta)
PY

#!/usr/bin/env bash
# Triaxial test of a small loose sample (tests/cli/triaxial_small.toml), from the outputs:
# - the servo reaches the confining pressure and holds the platen stress within 1 % of it over
#   the last hold_checks checks of consolidation (checked on triaxial_consolidation.csv);
# - the membrane's lateral stress stays within 2 % of the pressure over the whole shearing;
# - the deviator rises to a peak;
# - the sample bulges: the radius at mid-height grows more than at the ends;
# - 1 and 2 threads give the same state hash.
# Usage: triaxial_test.sh MICPDEM SCENARIO
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2" --out "$work/out" --threads 1 --quiet >"$work/log" 2>&1 || { cat "$work/log"; exit 1; }
python3 - "$work/out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
t = json.load(open(os.path.join(out, "summary.json")))["triaxial"]
print(json.dumps(t, indent=1))
p = t["confining_pressure"]
assert t["consolidated"], "the servo did not reach the confining pressure"
rows = list(csv.DictReader(open(os.path.join(out, "triaxial_consolidation.csv"))))
held = rows[-5:]
worst = max(abs(float(r["axial_stress [Pa]"]) - p) / p for r in held)
print(f"consolidation: platen stress within {100 * worst:.3f} % over the last {len(held)} checks")
assert worst <= 0.01, worst
shear = list(csv.DictReader(open(os.path.join(out, "triaxial.csv"))))
assert len(shear) > 50, len(shear)
lateral = max(abs(float(r["lateral_stress [Pa]"]) - p) / p for r in shear)
print(f"shearing: lateral stress within {100 * lateral:.3f} % of the pressure")
assert lateral <= 0.02, lateral
assert t["peak_deviator"] > 0.2 * p, t["peak_deviator"]
assert t["axial_strain_at_end"] >= 0.079, t["axial_strain_at_end"]
print(f"bulging: mid-height radius {100 * t['mid_height_radius_change']:+.2f} %, "
      f"ends {100 * t['end_radius_change']:+.2f} %")
assert t["mid_height_radius_change"] > t["end_radius_change"] + 0.01, "no bulging"
assert t["mid_height_radius_change"] > 0
print("triaxial_test: ok")
PY
# Same bits on 1 and 2 threads (membrane forces are applied serially): 20 000 steps, through the
# consolidation into the shearing.
"$1" run "$2" --out "$work/t1" --threads 1 --quiet --max-steps 20000 >"$work/log1" 2>&1
OMP_WAIT_POLICY=PASSIVE "$1" run "$2" --out "$work/t2" --threads 2 --quiet --max-steps 20000 \
  >"$work/log2" 2>&1
python3 - "$work/t1/summary.json" "$work/t2/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(f))["state_hash"] for f in sys.argv[1:3])
print(f"state hash 1 thread {a}, 2 threads {b}")
assert a == b
PY

#!/usr/bin/env bash
# Issue acceptance test: a frictional sample's heap angle rises with the grain friction angle
# (monotonic over 3 values, small samples). Runs the sweep example (3 cases, 2 at once) and checks
# sweep.csv: every case completed, one row per friction angle in case order, and theta_deg
# strictly increasing with friction. Usage: sweep_heap_friction_test.sh MICPDEM SCENARIO
set -euo pipefail
micpdem="$1"
scenario="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$micpdem" sweep "$scenario" --out "$work/out" --jobs 2 --threads-per-job 1
python3 - "$work/out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(out, "sweep.csv"))))
key = "material.sand.friction_angle_deg"
print("friction_deg theta_deg eta repose_deg converged steps")
for r in rows:
    print(r[key], r["heap.theta_deg"], r["heap.eta"], r["heap.repose_angle_deg"],
          r["heap.converged"], r["steps"])
assert [r["case"] for r in rows] == ["case_000", "case_001", "case_002"], rows
assert [float(r[key]) for r in rows] == [15.0, 25.0, 35.0]
assert all(r["status"] == "completed" for r in rows), [r["status"] for r in rows]
theta = [float(r["heap.theta_deg"]) for r in rows]
assert theta[0] < theta[1] < theta[2], f"heap angle not rising with friction: {theta}"
# The table agrees with each case's own summary.
for r in rows:
    h = json.load(open(os.path.join(out, r["case"], "summary.json")))["heap"]
    assert abs(h["theta_deg"] - float(r["heap.theta_deg"])) <= 1e-12 * abs(h["theta_deg"]), r
sweep = json.load(open(os.path.join(out, "sweep.json")))
assert sweep["failed"] == 0 and len(sweep["cases"]) == 3
print("sweep_heap_friction_test: ok")
PY

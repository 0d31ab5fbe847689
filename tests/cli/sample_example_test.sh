#!/usr/bin/env bash
# Runs a shipped [sample] scenario and checks what summary.json reports about the generated sample
# (porosity within 0.005 of the target, grading within 1 % passing, clump fraction within one
# clump of the request, every clump made), then starts a second run from the saved packing.txt and
# checks that it has the same spheres and clumps.
# Usage: sample_example_test.sh MICPDEM SCENARIO
set -euo pipefail
micpdem="$1"
scenario="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$micpdem" run "$scenario" --out "$work/gen" --threads 2 --quiet >"$work/gen.log"
cat >"$work/reuse.toml" <<TOML
[simulation]
time_step = 1e-7
gravity = [0, 0, -9.81]
[stop]
max_steps = 10
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 5e7
[[particles]]
type = "file"
file = "$work/gen/packing.txt"
material = "sand"
TOML
"$micpdem" run "$work/reuse.toml" --out "$work/reuse" --quiet >"$work/reuse.log"
python3 - "$work" <<'PY'
import json, sys, os
work = sys.argv[1]
gen = json.load(open(os.path.join(work, "gen", "summary.json")))
s = gen["sample"]
print(json.dumps(s, indent=1))
assert abs(s["porosity"] - s["target_porosity"]) <= 0.005, s["porosity"]
assert s["max_grading_deviation_percent_passing"] < 1.0, s["max_grading_deviation_percent_passing"]
size = s["clump_size"]
if s["clump_fraction_requested"] > 0:
    want = s["clump_fraction_requested"] * s["spheres"]
    assert abs(s["grains_in_clumps"] - want) <= size, (s["grains_in_clumps"], want)
assert gen["clumps"] == s["clumps"] + s["template_clumps"], gen["clumps"]
assert os.path.getsize(os.path.join(work, "gen", "grading.csv")) > 0
reuse = json.load(open(os.path.join(work, "reuse", "summary.json")))
assert reuse["particles"] == gen["particles"], (reuse["particles"], gen["particles"])
assert reuse["clumps"] == gen["clumps"], (reuse["clumps"], gen["clumps"])
print("sample_example_test: ok")
PY

#!/usr/bin/env bash
# UCS of a small bonded sample: the stress must rise to a peak and fall after it (bonds breaking),
# and the platen stress must agree with the Love-Weber stress of the grains within 5 % between 20
# and 90 % of the peak on the rising branch.
# Usage: ucs_test.sh MICPDEM SCENARIO
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2" --out "$work/out" --threads 1 --quiet >"$work/log" 2>&1 || { cat "$work/log"; exit 1; }
python3 - "$work/out" <<'PY'
import json, os, sys
out = sys.argv[1]
c = json.load(open(os.path.join(out, "summary.json")))["compression"]
print(json.dumps(c, indent=1))
assert c["peak_found"], "no peak"
assert c["peak_stress"] > 0
assert c["broken_bond_fraction"] > 0
assert c["love_weber_max_relative_difference_20_90_percent_of_peak"] < 0.05
assert os.path.getsize(os.path.join(out, "compression.csv")) > 0
# The curve's maximum over every row: the largest axial stress of compression.csv, at least the
# (possibly quasi-static) peak.
rows = [l.split(",") for l in open(os.path.join(out, "compression.csv")).read().splitlines()[1:]]
largest = max(rows, key=lambda r: float(r[2]))
assert abs(c["max_stress"] - float(largest[2])) <= 1e-9 * c["max_stress"], (c["max_stress"], largest)
assert abs(c["strain_at_max_stress"] - float(largest[1])) <= 1e-12, largest
assert c["max_stress"] >= c["peak_stress"]
print("ucs_test: ok")
PY

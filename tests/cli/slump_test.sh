#!/usr/bin/env bash
# Slump box (tests/cli/slump_small.toml): the two short walls go at once, the beads flow out on
# both ends, and the test must come to rest with a converged profile. The slump is symmetric:
# the two flanks cross half the heap height at x positions mirror to each other within 2 bins.
# Usage: slump_test.sh MICPDEM SCENARIO
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2" --out "$work/out" --threads 1 --quiet >"$work/log" 2>&1 || { cat "$work/log"; exit 1; }
python3 - "$work/out" <<'PY'
import csv, json, math, os, sys
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))["slump"]
print(json.dumps(s, indent=1))
assert s["converged"], s["end"]
rows = [(float(r["radius [m]"]), float(r["height [m]"]))
        for r in csv.DictReader(open(os.path.join(out, "slump_profile.csv")))]
h = max(z for _, z in rows)
left = min(x for x, z in rows if z >= 0.5 * h)
right = max(x for x, z in rows if z >= 0.5 * h)
print(f"half-height crossings: {1e3 * left:.2f} mm and {1e3 * right:.2f} mm")
assert left < 0 < right
assert abs(left + right) <= 2 * s["bin_width"] + 1e-12, (left, right)
assert math.isfinite(s["repose_angle_deg"]) and 0 < s["repose_angle_deg"] < 90
print("slump_test: ok")
PY

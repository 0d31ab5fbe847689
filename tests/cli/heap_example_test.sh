#!/usr/bin/env bash
# Runs a heap scenario end to end and checks its outputs: the mould was removed, the heap profile
# and convergence CSVs exist, and summary.json has a finite fit (theta between 5 and 60 deg, a
# positive height and base half-width, the fitted RMSE below a fifth of the height).
# Usage: heap_example_test.sh MICPDEM SCENARIO
set -euo pipefail
micpdem="$1"
scenario="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$micpdem" run "$scenario" --out "$work/out" --threads 2 --quiet >"$work/log"
python3 - "$work/out" <<'PY'
import json, os, sys, math
out = sys.argv[1]
h = json.load(open(os.path.join(out, "summary.json")))["heap"]
print(json.dumps(h, indent=1))
assert h["mould_removed_at"] > 0
assert h["measurements"] >= 2
assert 5 < h["theta_deg"] < 60, h["theta_deg"]
assert h["height"] > 0 and h["base_half_width"] > 0
assert h["fit_rmse"] < 0.2 * h["height"], (h["fit_rmse"], h["height"])
for f in ("heap_profile.csv", "heap_convergence.csv"):
    assert os.path.getsize(os.path.join(out, f)) > 0, f
print("heap_example_test: ok")
PY

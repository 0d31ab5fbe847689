#!/usr/bin/env bash
# A DEM scenario runs with the unit-cell bond table (data/unitcell_bond_params.csv) instead of the
# default one: bonds are made with its parameters and the run completes (a short smoke run).
# Usage: unitcell_table_example_test.sh MICPDEM SCENARIO
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2" --out "$work/out" --threads 1 --quiet --max-steps 2000 >"$work/log" 2>&1 ||
  { cat "$work/log"; exit 1; }
python3 - "$work/out" <<'PY'
import json, os, sys
s = json.load(open(os.path.join(sys.argv[1], "summary.json")))
assert s["status"] == "completed", s["status"]
assert s["bonds"]["created"] > 0, s["bonds"]
print("unitcell_table_example_test: ok,", s["bonds"]["created"], "bonds")
PY

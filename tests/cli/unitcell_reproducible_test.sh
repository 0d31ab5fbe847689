#!/usr/bin/env bash
# micpdem unitcell gives the same bits in every run and at any thread count: three separate
# processes (two on one thread, one on two) on the default mesh at 20 % and 100 % (through the
# high-order mesh repair), tension onto the cut-off plateau; curves, table and the summary's
# full-precision numbers compared bit for bit. Gmsh's default surface algorithm once made the node positions differ from run to
# run (docs/unitcell.md, Geometry and mesh).
# Usage: unitcell_reproducible_test.sh MICPDEM SOURCE_DIR
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/cell.toml" <<'TOML'
[levels]
percent = [20, 100]
[load]
cases = ["tension"]
steps = 3
final_multiple = 2.0
TOML
printf '[table]\nfriction_source = "%s/data/cementation_bond_params.csv"\n' "$2" >> "$work/cell.toml"
run() { "$1" unitcell "$work/cell.toml" --out "$work/$2" --threads "$3" --quiet > "$work/$2.log" 2>&1 ||
  { cat "$work/$2.log"; exit 1; }; }
run "$1" a 1
run "$1" b 1
run "$1" c 2
for f in curves.csv bond_params.csv; do
  cmp "$work/a/$f" "$work/b/$f" || { echo "FAIL: $f differs between two runs"; exit 1; }
  cmp "$work/a/$f" "$work/c/$f" || { echo "FAIL: $f differs between 1 and 2 threads"; exit 1; }
done
# summary.json holds stiffness and peak to all 17 digits (the CSVs round to 9): compare those
# bits too, timings aside.
python3 - "$work" <<'PY'
import json, sys
def results(run):
    s = json.load(open(f"{sys.argv[1]}/{run}/summary.json"))
    drop = ("seconds", "mesh_seconds")
    return [{k: (v if not isinstance(v, dict) else {a: b for a, b in v.items() if a not in drop})
             for k, v in level.items() if k not in drop} for level in s["levels"]]
a = results("a")
assert a and "tension" in a[0], a
assert results("b") == a, ("two runs differ", a, results("b"))
assert results("c") == a, ("1 and 2 threads differ", a, results("c"))
PY
grep -q "^100,tension" "$work/a/curves.csv" || { echo "FAIL: no 100 % tension curve"; exit 1; }
# The PNGs are drawn into .part files and renamed: complete images, no leftovers.
if command -v gnuplot >/dev/null; then
  [ -s "$work/a/curves_tension.png" ] || { echo "FAIL: no curves_tension.png"; exit 1; }
  ! ls "$work/a"/*.part >/dev/null 2>&1 || { echo "FAIL: .part files left"; exit 1; }
  grep -q "set output 'curves_tension.png'" "$work/a/plot.gp" || { echo "FAIL: plot.gp"; exit 1; }
fi
echo "unitcell_reproducible_test: ok"

#!/usr/bin/env bash
# A small UCS with [damage] on: the summary has the damage metrics and a classification, every
# level of the rising branch is reached, the CSV grids and per-pair CSVs are written, the
# ParaView snapshots carry the strain, and (with gnuplot) every PNG is valid and has the size the
# summary states. A bad [damage] key fails with a one-line error and exit code 2.
# Usage: damage_test.sh MICPDEM SCENARIO
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" run "$2" --out "$work/out" --threads 1 --quiet >"$work/log" 2>&1 || { cat "$work/log"; exit 1; }
python3 - "$work/out" "$work/log" <<'PY'
import csv, json, os, struct, sys
out, log = sys.argv[1], sys.argv[2]
d = json.load(open(os.path.join(out, "summary.json")))["damage"]
assert d["status"] == "analysed", d["status"]
assert d["classification"] in ("bulging", "vertical split", "shear band", "spalling", "mixed", "none")
for key in ("bulging_index", "localisation", "spalled_fraction", "crack_plane", "modes"):
    assert key in d["final"], key
before = [l for l in d["levels"] if l["branch"] == "before"]
assert [l["fraction_of_peak"] for l in before] == [0.1, 0.2, 0.5, 0.75, 1.0]
assert all(l["reached"] for l in before)
# Levels are kept states: each within 10 % of the peak of its target (a row every 250 steps).
for l in before:
    assert abs(l["load_over_peak"] - l["fraction_of_peak"]) < 0.1, l
    rows = list(csv.reader(open(os.path.join(out, l["pairs_csv"]))))
    assert len(rows) - 1 == d["reference_pairs"], (len(rows), d["reference_pairs"])
assert before[-1]["load_over_peak"] == 1.0
maps = d["maps"]
assert len(maps) == 4 * sum(1 for l in d["levels"] if l["reached"])
for m in maps:
    grid = list(csv.reader(open(os.path.join(out, m["csv"]))))
    assert len(grid) > 10
# The surface pair networks: two views per reached level, each segment a surface pair whose
# distance change is the per-pair CSV's.
networks = d["networks"]
assert len(networks) == 2 * sum(1 for l in d["levels"] if l["reached"])
for n in networks:
    rows = list(csv.reader(open(os.path.join(out, n["csv"]))))
    assert len(rows) - 1 == n["segments"] > 20, (n["csv"], len(rows))
    assert all(float(r[5]) in (0.0, 1.0) for r in rows[1:])
if d["images_written"]:
    for m in maps + networks:
        data = open(os.path.join(out, m["png"]), "rb").read(24)
        assert data[:8] == b"\x89PNG\r\n\x1a\n", m["png"]
        assert data[12:16] == b"IHDR"
        w, h = struct.unpack(">II", data[16:24])
        assert (w, h) == (m["width"], m["height"]), (m["png"], w, h)
    # The script names the final PNGs (rerunnable in the folder); no partial file is left.
    assert ".part" not in open(os.path.join(out, "damage_maps.gp")).read()
    assert not [f for f in os.listdir(out) if f.endswith(".part")]
else:
    assert "no PNG images" in open(log).read()
vtu = sorted(f for f in os.listdir(out) if f.startswith("particles_") and f.endswith(".vtu"))[-1]
assert 'Name="green_lagrange_strain" NumberOfComponents="9"' in open(os.path.join(out, vtu)).read()
assert os.path.exists(os.path.join(out, "damage_pairs.pvd"))
print(json.dumps(d["final"], indent=1))
print("damage_test: ok")
PY
# Bad input: one line naming the file, the key, the value and what is valid; exit code 2.
sed 's/^branch = "both"/levels = [0.5, 1.5]/' "$2" >"$work/bad.toml"
set +e
"$1" run "$work/bad.toml" --out "$work/bad" --quiet >"$work/bad.log" 2>&1
code=$?
set -e
[ "$code" -eq 2 ] || { echo "bad [damage] levels: exit code $code, expected 2"; cat "$work/bad.log"; exit 1; }
grep -q "\[damage\] key 'levels' = 1.5: must be" "$work/bad.log" || { cat "$work/bad.log"; exit 1; }
[ "$(wc -l <"$work/bad.log")" -eq 1 ] || { cat "$work/bad.log"; exit 1; }
[ ! -e "$work/bad" ] || { echo "a bad scenario wrote $work/bad"; exit 1; }
echo "damage_test: bad input ok"

#!/usr/bin/env bash
# Bonded-cylinder compression cross-check: micpdem vs YADE 2023.02a.
# Usage (from anywhere): tools/crosscheck/run_cylinder.sh [OUTDIR]   (default /tmp/cyl)
#   MICPDEM_BIN: the micpdem binary (default build/micpdem, relative to the repository root)
#   CC_PACK: another packing file for both codes (default cylinder_packing.txt); micpdem then runs a
#     copy of micpdem_cylinder.toml in OUTDIR whose [[particles]] file is CC_PACK. The platen
#     positions in the .toml and H0 below are those of cylinder_packing.txt: keep zmin/zmax unchanged.
# Packing (already in cylinder_packing.txt): yade -n -x tools/crosscheck/make_cylinder_packing.py
#   then python3 tools/crosscheck/fix_overlaps.py (both from the repository root).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-/tmp/cyl}"
mkdir -p "$out"
if [ -n "${CC_PACK:-}" ]; then export CC_PACK="$(cd "$(dirname "$CC_PACK")" && pwd)/$(basename "$CC_PACK")"; fi
cd "$root"
toml="$here/micpdem_cylinder.toml"
if [ -n "${CC_PACK:-}" ]; then
  toml="$out/micpdem_cylinder.toml"
  sed "s|^file = \"cylinder_packing.txt\"|file = \"$CC_PACK\"|" "$here/micpdem_cylinder.toml" > "$toml"
  grep -q "^file = \"$CC_PACK\"" "$toml" || { echo "run_cylinder.sh: could not set the packing in $toml" >&2; exit 1; }
fi
if [ -z "${SKIP_RUN:-}" ]; then
  "${MICPDEM_BIN:-build/micpdem}" run "$toml" --out "$out/mic" --overwrite > "$out/mic.log" 2>&1
  CC_OUT="$out/yade_history.csv" yade -n -x "$here/yade_cylinder.py" > "$out/yade.log" 2>&1
fi
python3 - "$out" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
A, H0 = math.pi * 0.012**2, 0.0439991135 - 5.29764467e-05   # cylinder r = 12 mm; platens at zmax, zmin
V = 0.5 * H0
def peak(rows):
    return max(rows, key=lambda r: r[1])
m = [(float(r['time [s]']) * V / H0, float(r['top_force_z [N]']) / A, int(r['broken_bonds [-]']))
     for r in csv.DictReader(open(f"{out}/mic/history.csv"))]
cr = list(csv.DictReader(open(f"{out}/mic/cracks.csv")))
mt = sum(1 for c in cr if c['mode'] == 'tension'); ms = sum(1 for c in cr if c['mode'] == 'shear')
mt0 = sum(1 for c in cr if c['mode'] == 'tension' and int(c['step']) == 0)
y = [(float(r['strain']), float(r['top_fz']) / A, int(r['broken_tension']) + int(r['broken_shear']))
     for r in csv.DictReader(open(f"{out}/yade_history.csv"))]
yr = json.loads([l for l in open(f"{out}/yade.log") if l.startswith('RESULT ')][0][7:])
def smooth(rows, k=5):   # centred moving average over 2k+1 rows (11 rows = 1100 steps = 1.1e-3 strain)
    return [(rows[i][0], sum(r[1] for r in rows[max(0, i - k):i + k + 1]) / len(rows[max(0, i - k):i + k + 1]), rows[i][2])
            for i in range(len(rows))]
pm, py = peak(m), peak(y)
sm, sy = peak(smooth(m)), peak(smooth(y))
print(f"{'':26s} {'micpdem':>12s} {'YADE':>12s} {'rel diff':>9s}")
def row(name, a, b):
    print(f"{name:26s} {a:12.5g} {b:12.5g} {(a - b) / b if b else float('nan'):9.2%}")
row('bonds surviving step 0', int([l for l in open(f"{out}/mic.log") if 'bonds created' in l][0].split()[4]) - mt0, yr['bonds_made'])
row('peak axial stress [Pa]', pm[1], py[1])
row('strain at peak [-]', pm[0], py[0])
row('peak, smoothed [Pa]', sm[1], sy[1])
row('strain at smoothed peak', sm[0], sy[0])
row('broken after step 0', len(cr) - mt0, yr['broken_tension'] + yr['broken_shear'])
row('  tension', mt - mt0, yr['broken_tension'])
row('  shear', ms, yr['broken_shear'])
print(f"micpdem: {len(cr)} breaks in all, {mt0} of them tension breaks at step 0 (gap bonds, YADE reference); YADE deletes those in its bonding step, so they are not in its count")
for e in (0.005, 0.01, 0.02, 0.03, 0.04):
    a = min(m, key=lambda r: abs(r[0] - e)); b = min(y, key=lambda r: abs(r[0] - e))
    print(f"strain {e:5.3f}: stress mic {a[1]:10.4g} yade {b[1]:10.4g} Pa; broken mic {a[2]} yade {b[2]}")
PY

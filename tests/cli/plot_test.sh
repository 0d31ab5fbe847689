#!/usr/bin/env bash
# micpdem plot on a result folder: PNG and SVG of the heap profile and history next to the data;
# with an experiment file; without gnuplot in PATH one warning line and exit code 0 (the scripts
# are still written); a bad experiment file is a one-line error with exit code 2.
set -u
micpdem="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mkdir "$work/r"
printf 'radius [m],height [m],fitted_height [m]\n0.005,0.03,0.031\n0.015,0.024,0.023\n0.025,0.012,0.013\n' \
  >"$work/r/heap_profile.csv"
printf 'step,time [s],kinetic_energy [J],unbalanced_force_ratio [-]\n0,0,1e-3,nan\n100,0.01,1e-4,0.5\n200,0.02,1e-5,0.1\n' \
  >"$work/r/history.csv"
printf '# strain [-], stress [Pa]\n0,0\n0.01,1e5\n' >"$work/curve.csv"
if command -v gnuplot >/dev/null; then
  "$micpdem" plot "$work/r" --experiment "$work/curve.csv" --width 500 --height 400 >"$work/out" 2>"$work/err" ||
    fail "exit $?: $(cat "$work/err")"
  for f in heap_profile.png heap_profile.svg history.png history.svg heap_profile.gp history.gp; do
    [ -s "$work/r/$f" ] || fail "missing $f"
  done
  python3 -c "
import struct, sys
b = open(sys.argv[1], 'rb').read(24)
assert b[:8] == b'\x89PNG\r\n\x1a\n' and b[12:16] == b'IHDR', b
assert struct.unpack('>II', b[16:24]) == (500, 400), struct.unpack('>II', b[16:24])
" "$work/r/heap_profile.png" || fail "heap_profile.png is not a 500 x 400 PNG"
  # The script re-runs by hand in the folder.
  (cd "$work/r" && rm heap_profile.png && gnuplot heap_profile.gp) && [ -s "$work/r/heap_profile.png" ] ||
    fail "heap_profile.gp does not re-run"
fi
rm -f "$work/r"/*.png "$work/r"/*.svg "$work/r"/*.gp
PATH=/nonexistent "$micpdem" plot "$work/r" >"$work/out" 2>"$work/err"
code=$?
[ "$code" -eq 0 ] || fail "without gnuplot: exit code $code: $(cat "$work/err")"
[ "$(wc -l <"$work/err")" -eq 1 ] && grep -q "gnuplot-nox" "$work/err" || fail "without gnuplot: $(cat "$work/err")"
[ -s "$work/r/heap_profile.gp" ] || fail "without gnuplot: no script"
printf '0,0\n0.01,high\n' >"$work/bad.csv"
"$micpdem" plot "$work/r" --experiment "$work/bad.csv" >/dev/null 2>"$work/err"
code=$?
[ "$code" -eq 2 ] && [ "$(wc -l <"$work/err")" -eq 1 ] && grep -q "bad.csv" "$work/err" ||
  fail "bad experiment: exit $code: $(cat "$work/err")"
# A sweep folder over simulation.seed: micpdem plot draws the seed band of its cases' curves,
# whose numbers are the pointwise mean and min-max of the two cases.
mkdir -p "$work/sw/case_000" "$work/sw/case_001"
printf '{"parameters": [{"key": "simulation.seed"}], "cases": [
  {"case": "case_000", "folder": "case_000", "status": "completed", "values": {"simulation.seed": 1}},
  {"case": "case_001", "folder": "case_001", "status": "completed", "values": {"simulation.seed": 2}}]}\n' \
  >"$work/sw/sweep.json"
for k in 0 1; do
  printf '{"status": "completed", "seed": %d}\n' $((k + 1)) >"$work/sw/case_00$k/summary.json"
  printf 'time [s],axial_strain [-],axial_stress [Pa]\n0,0,0\n1,0.01,%d\n' $(((k + 1) * 10000)) \
    >"$work/sw/case_00$k/compression.csv"
done
PATH=/nonexistent "$micpdem" plot "$work/sw" >"$work/out" 2>"$work/err"
code=$?
[ "$code" -eq 0 ] && [ -s "$work/sw/seed_band_compression.gp" ] || fail "sweep seed band: $code $(cat "$work/err")"
grep -q "filledcurves" "$work/sw/seed_band_compression.gp" || fail "no band in seed_band_compression.gp"
# Last row at 1 %: mean 15 kPa, min 10, max 20 kPa (in Pa).
tail -1 "$work/sw/seed_band_compression.csv" | grep -q '^0.01,15000,7071.06781,10000,20000$' ||
  fail "band numbers: $(tail -1 "$work/sw/seed_band_compression.csv")"
if command -v gnuplot >/dev/null; then
  "$micpdem" plot "$work/sw" >"$work/out" 2>"$work/err" && [ -s "$work/sw/seed_band_compression.png" ] ||
    fail "no seed_band_compression.png: $(cat "$work/err")"
fi
# A sweep without a seed key has nothing to plot: exit code 2.
sed -i 's/simulation.seed/bonds.normal_cohesion/g' "$work/sw/sweep.json"
"$micpdem" plot "$work/sw" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "seed bands" "$work/err" || fail "sweep without seeds: $(cat "$work/err")"
echo "plot_test: ok"

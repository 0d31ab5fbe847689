#!/usr/bin/env bash
# micpdem report: one self-contained HTML page for a result folder (with laboratory data), a sweep
# and a calibration; it must load nothing from the network, render in headless Chromium without
# console errors (its inline script writes the number of plots into the page, read back from the
# DOM), and a screenshot is kept (report.png in the ctest working folder). Bad input: one line,
# exit code 2, no file.
# Usage: report_test.sh MICPDEM SOURCE_DIR SCREENSHOT_FOLDER
set -uo pipefail
micpdem=$1
source_dir=$2
keep=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP_WORK:-}" ] && trap - EXIT && echo "work: $work"
fail() { echo "FAIL: $*"; exit 1; }
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || fail "chromium not found (scripts/install-deps.sh installs it)"
cd "$work"

# A result folder (the small impact run, with a measured curve next to it), a two-case sweep
# and a small calibration.
cp "$source_dir/tests/cli/calibration/impact.toml" .
"$micpdem" run impact.toml --out run --quiet >run.log 2>&1 || { cat run.log; exit 1; }
sed 's/^max_time = .*/max_time = 0.01/' impact.toml >sweep.toml
printf '\n[sweep]\n"material.grain.normal_restitution" = [0.3, 0.6]\n"simulation.seed" = [1, 2]\n' >>sweep.toml
"$micpdem" sweep sweep.toml --out sweep >sweep.log 2>&1 || { cat sweep.log; exit 1; }
ke=$(python3 -c "import json; print(json.load(open('run/summary.json'))['final']['kinetic_energy'])")
cat >calibration.toml <<TOML
[calibration]
max_evaluations = 4
design_points = 3
local_method = "none"
seeds = [1, 2]
[[experiment]]
name = "impact"
scenario = "impact.toml"
[[parameter]]
name = "restitution"
keys = "material.grain.normal_restitution"
lower = 0.4
upper = 0.8
[[target]]
feature = "final.kinetic_energy"
value = $ke
tolerance = $(python3 -c "print(0.02 * $ke)")
TOML
"$micpdem" calibrate calibration.toml --out calibration --jobs 2 --quiet >calibrate.log 2>&1 || { cat calibrate.log; exit 1; }
printf '# a made-up heap table in the shared data format\ntreatment_days,exp_theta_deg,exp_theta_pm,exp_eta,exp_eta_pm\n0,17,1,0.23,0.01\n' >heap_lab.csv

# Two made-up UCS results at 35 % cementation that differ only by their seed (the same
# scenario_without_seed_hash), with a slump profile, a bulging profile and a grading, and a peak
# table of three levels: the report draws one seed band, compares only the 35 % row (mean +- sd),
# titles the slump by its repose angle and plots the bulging and grading.
for seed in 1 2; do
  mkdir "ucs$seed"
  python3 - "ucs$seed" "$seed" <<'PY'
import json, sys
folder, seed = sys.argv[1], int(sys.argv[2])
slope = 1.0e8 * seed  # Pa per unit strain
json.dump({"name": "ucs-made-up", "status": "completed", "seed": seed,
           "scenario_without_seed_hash": "0123456789abcdef",
           "cementation": {"model": "homogeneous", "level": 35.0},
           "compression": {"peak_stress": slope * 0.02, "strain_at_peak": 0.02},
           "slump": {"theta_deg": 41.0, "eta": 0.8, "repose_angle_deg": 20.0 + seed},
           "triaxial": {"mid_height_radius_change": 0.02, "end_radius_change": 0.005},
           "damage": {"final": {"mid_height_radial_growth": 0.015, "end_radial_growth": 0.002}}},
          open(folder + "/summary.json", "w"))
with open(folder + "/compression.csv", "w") as f:
    f.write("time [s],axial_strain [-],axial_stress [Pa]\n")
    for i in range(21):
        f.write(f"{i},{0.001 * i},{slope * 0.001 * i}\n")
with open(folder + "/slump_profile.csv", "w") as f:
    f.write("radius [m],height [m],fitted_height [m]\n")
    for i in range(-5, 6):
        f.write(f"{0.002 * i},{0.01 - 0.0018 * abs(i)},{0.01 - 0.0018 * abs(i)}\n")
with open(folder + "/triaxial_radius_profile.csv", "w") as f:
    f.write("height_fraction [-],radius_at_shear_start [m],radius_at_end [m]\n")
    for k in range(8):
        f.write(f"{(k + 0.5) / 8},0.008,{0.008 * (1.02 - 0.01 * abs(k - 3.5) / 3.5)}\n")
with open(folder + "/damage_radius_profile.csv", "w") as f:
    f.write("height_fraction [-],radius_at_load_start [m],radius_at_end [m]\n0.25,0.008,0.0081\n0.5,nan,nan\n0.75,0.008,0.0082\n")
with open(folder + "/grading.csv", "w") as f:
    f.write("diameter [m],target_passing [%],achieved_passing [%]\n0.0002,0,0\n0.0004,50,49\n0.0008,100,100\n")
PY
done
printf 'cementation_percent,peak_stress_kpa,strain_at_peak_percent\n20,1029.66,12\n35,1837.05,10\n70,2590.87,7.5\n' >ucs_lab.csv

# Real runs that differ only by their seed (--set simulation.seed), and one with another
# restitution: the first two are one ensemble (summary.json's scenario_without_seed_hash), the
# third is not in it.
for k in 1 2; do
  "$micpdem" run impact.toml --out "seed$k" --quiet --set simulation.seed=$k >>run.log 2>&1 || { cat run.log; exit 1; }
done
"$micpdem" run impact.toml --out other --quiet --set simulation.seed=3 \
  --set material.grain.normal_restitution=0.5 >>run.log 2>&1 || { cat run.log; exit 1; }

"$micpdem" report run sweep calibration ucs1 ucs2 seed1 seed2 other --experiment heap_lab.csv --experiment ucs_lab.csv --out report.html >report.log 2>&1 || { cat report.log; exit 1; }
[ -s report.html ] || fail "no report.html"
grep -q "<svg" report.html || fail "no inline SVG"
! grep -Eq '(src|href)="(https?:)?//' report.html || fail "the page loads something from the network"
grep -q "Calibration" report.html && grep -q "Sweep" report.html || fail "a section is missing"
grep -q "Model vs experiment" report.html || fail "no model-vs-experiment table"
python3 - report.html <<'PY' || fail "seed band, level matching or plot titles (above)"
import re, sys
html = open(sys.argv[1]).read()
def need(cond, what):
    if not cond:
        print("report check failed:", what)
        sys.exit(1)
need("Seed ensemble: ucs-made-up (2 seeds)" in html, "no seed ensemble of the two UCS runs")
need(html.count('class="band"') >= 2, "fewer than 2 seed bands (compression, slump)")
# The calibration at seeds 1 and 2: its best point's runs are an ensemble too.
need("Seed ensemble: Best point: impact (2 seeds)" in html, "no ensemble of the best point's seeds")
# Only the 35 % row of the three-level table is compared, and as mean +- sd over the seeds.
need("ucs_lab.csv, 35 % cementation" in html, "the 35 % row is not compared")
need("20 % cementation" not in html and "70 % cementation" not in html, "rows of other levels shown")
need(re.search(r"<td>3000 ± 1414.2 \(2 seeds\)</td>", html), "peak stress not as mean +- sd [kPa]")
# The model is drawn over the laboratory points: in the UCS plot the lab group comes first.
svg = html[html.index("ucs-made-up: unconfined compression"):]
svg = svg[:svg.index("</svg>")]
need(0 <= svg.find('<g opacity="0.60">') < svg.find("<g>"), "the lab data is drawn over the model")
need("slump profile (repose angle = 21" in html, "the slump title lacks the repose angle")
need("Seed ensemble: impact (2 seeds)" in html and "Seed ensemble: impact (3 seeds)" not in html,
     "the --set seed runs are not one ensemble of 2")
# The sweep over two restitutions x two seeds: one ensemble per restitution.
need("Seed ensemble: material.grain.normal_restitution = 0.3 (2 seeds)" in html, "no sweep ensemble")
need("bulging profile (membrane) (radius change: mid-height +2.00 %" in html, "no bulging profile plot")
need("bulging profile (outer grains) (radius change: mid-height +1.50 %" in html, "no [damage] bulging plot")
need("grading (passing by mass)" in html, "no grading plot")
PY

profile=$(mktemp -d)
"$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --enable-logging=stderr --v=0 --virtual-time-budget=5000 \
  --dump-dom "file://$work/report.html" >dom.html 2>chromium.log || { cat chromium.log; fail "chromium failed"; }
grep -Eo 'rendered [0-9]+ of [0-9]+ plots' dom.html >status.txt || fail "the page's script did not run: $(grep -o 'render-status[^<]*' dom.html)"
read -r _ shown _ total _ <status.txt
[ "$shown" -gt 0 ] && [ "$shown" -eq "$total" ] || fail "rendered $shown of $total plots"
if grep -E 'CONSOLE.*(Error|error)|Uncaught' chromium.log; then fail "console errors"; fi
rm -rf "$profile"
profile=$(mktemp -d)
"$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --window-size=1200,2400 --screenshot="$work/report.png" \
  "file://$work/report.html" >/dev/null 2>&1 || fail "no screenshot"
rm -rf "$profile"
[ -s report.png ] || fail "empty screenshot"
mkdir -p "$keep" && cp report.png report.html "$keep/"

# Bad input: a folder without results; a missing experiment file.
mkdir empty
"$micpdem" report empty --out bad.html >/dev/null 2>err.txt; code=$?
[ "$code" -eq 2 ] || fail "exit code $code for an empty folder"
[ "$(wc -l <err.txt)" -eq 1 ] && grep -q "empty" err.txt || fail "message: $(cat err.txt)"
"$micpdem" report run --experiment nosuch.csv --out bad.html >/dev/null 2>err.txt; code=$?
[ "$code" -eq 2 ] && grep -q "nosuch.csv" err.txt || fail "missing experiment file: $code $(cat err.txt)"
[ ! -e bad.html ] || fail "bad input wrote a file"
echo "report_test: ok ($(cat status.txt); screenshot $keep/report.png)"

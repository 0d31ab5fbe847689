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
printf '\n[sweep]\n"material.grain.normal_restitution" = [0.3, 0.6]\n' >>sweep.toml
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

"$micpdem" report run sweep calibration --experiment heap_lab.csv --out report.html >report.log 2>&1 || { cat report.log; exit 1; }
[ -s report.html ] || fail "no report.html"
grep -q "<svg" report.html || fail "no inline SVG"
! grep -Eq '(src|href)="(https?:)?//' report.html || fail "the page loads something from the network"
grep -q "Calibration" report.html && grep -q "Sweep" report.html || fail "a section is missing"
grep -q "Model vs experiment" report.html || fail "no model-vs-experiment table"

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

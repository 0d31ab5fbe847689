#!/usr/bin/env bash
# SIGTERM / SIGINT to `micpdem calibrate` and `micpdem sweep` alone (not their process group, as
# `kill PID` does): the signal is forwarded to the runs, the command waits for them and exits with
# 128 + the signal; evaluations.csv then holds only whole rows of finished evaluations, no run is
# left behind, and the same command run again resumes and ends with the same evaluations and
# answer as an uninterrupted calibration. A sweep marks the cases it did not finish "interrupted".
# Usage: calibrate_signal_test.sh MICPDEM SOURCE_DIR
set -uo pipefail
micpdem=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP_WORK:-}" ] && trap - EXIT && echo "work: $work"
fail() { echo "FAIL: $*"; exit 1; }
cd "$work"
cp "$2/tests/cli/calibration/impact.toml" .
"$micpdem" run impact.toml --out truth --quiet >truth.log 2>&1 || { cat truth.log; fail "truth run"; }
ke=$(python3 -c "import json; print(json.load(open('truth/summary.json'))['final']['kinetic_energy'])")
cat >calibration.toml <<TOML
[calibration]
name = "impact-signal"
design_points = 4
local_method = "sbplx"
max_evaluations = 10
seeds = [1, 2]
[[experiment]]
name = "impact"
scenario = "impact.toml"
[[parameter]]
name = "restitution"
keys = "material.grain.normal_restitution"
lower = 0.3
upper = 0.9
start = 0.4
[[target]]
feature = "final.kinetic_energy"
value = $ke
tolerance = $(python3 -c "print(0.02 * $ke)")
TOML

"$micpdem" calibrate calibration.toml --out full --jobs 2 >full.log 2>&1 || { cat full.log; fail "uninterrupted calibration"; }

# SIGTERM once the first evaluation is logged.
"$micpdem" calibrate calibration.toml --out term --jobs 2 >term.log 2>term.err &
pid=$!
for _ in $(seq 1 1200); do
  rows=$(grep -c '^[0-9]' term/evaluations.csv 2>/dev/null || true)
  [ "${rows:-0}" -ge 1 ] && break
  sleep 0.02
done
kill -TERM "$pid"
wait "$pid"
code=$?
[ "$code" -eq 143 ] || { cat term.err; fail "exit code $code after SIGTERM (want 143)"; }
[ ! -e term/calibration.json ] || fail "the interrupted calibration wrote calibration.json"
grep -q "interrupted by SIGTERM" term.err && grep -q "run the same command again to resume" term.err ||
  fail "no resume message: $(cat term.err)"
# No run of it is left: every child was waited for.
if pgrep -f "$work/term/" >/dev/null; then fail "runs of the interrupted calibration still run"; fi
python3 - term/evaluations.csv <<'PY' || fail "evaluations.csv is not consistent"
import sys
text = open(sys.argv[1]).read()
assert text.endswith("\n"), "a half-written last line"
lines = [l for l in text.splitlines() if l and not l.startswith("#")]
header, rows = lines[0].split(","), [l.split(",") for l in lines[1:]]
assert rows, "no finished evaluation logged"
for r in rows:
    assert len(r) == len(header), f"row of {len(r)} cells, header {len(header)}: {r}"
indices = [int(r[0]) for r in rows]
assert len(set(indices)) == len(indices), f"an evaluation logged twice: {indices}"
print(f"interrupted calibration: {len(rows)} whole row(s), indices {sorted(indices)}")
PY
"$micpdem" calibrate calibration.toml --out term --jobs 2 >resume.log 2>&1 || { cat resume.log; fail "resume"; }
grep -q "evaluation(s) in evaluations.csv" resume.log || fail "the rerun did not read the log"
python3 - <<'PY' || fail "the resumed calibration differs from the uninterrupted one"
import csv, json
full, resumed = json.load(open("full/calibration.json")), json.load(open("term/calibration.json"))
assert [p["best"] for p in full["parameters"]] == [p["best"] for p in resumed["parameters"]]
assert full["best"]["objective"] == resumed["best"]["objective"]
assert full["evaluations"]["asked"] == resumed["evaluations"]["asked"]
assert resumed["evaluations"]["in_log_before"] >= 1
rows = lambda f: [r for r in csv.reader(l for l in open(f) if not l.startswith("#"))][1:]
key = lambda r: (int(r[0]), r[1], r[2], r[3])  # index, phase, parameter, objective
assert sorted(map(key, rows("full/evaluations.csv"))) == sorted(map(key, rows("term/evaluations.csv")))
print(f"resumed: {resumed['evaluations']['in_log_before']} from the log, "
      f"{resumed['evaluations']['run_now']} run now; best restitution {resumed['parameters'][0]['best']:.6g}"
      " as uninterrupted")
PY

# A sweep of 6 cases one at a time, SIGINT after the first completes.
sed 's/^max_time = .*/max_time = 0.2/' impact.toml >sweep.toml
printf '\n[sweep]\n"simulation.seed" = [1, 2, 3, 4, 5, 6]\n' >>sweep.toml
"$micpdem" sweep sweep.toml --out sweep --jobs 1 >sweep.log 2>sweep.err &
pid=$!
for _ in $(seq 1 1500); do
  [ -e sweep/case_001/log.txt ] && break  # made when case_001 starts: case_000 has ended
  sleep 0.02
done
kill -INT "$pid"
wait "$pid"
code=$?
[ "$code" -eq 130 ] || { cat sweep.err; fail "sweep: exit code $code after SIGINT (want 130)"; }
grep -q "interrupted by SIGINT" sweep.err || fail "sweep: no message: $(cat sweep.err)"
python3 - <<'PY' || fail "sweep.csv after SIGINT"
import csv
rows = list(csv.DictReader(open("sweep/sweep.csv")))
status = [r["status"] for r in rows]
assert len(rows) == 6 and status[0] == "completed", status
assert "interrupted" in status and "failed" not in status, status
print("interrupted sweep:", status)
PY
echo "calibrate_signal_test: ok"

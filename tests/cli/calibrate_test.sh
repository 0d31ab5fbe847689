#!/usr/bin/env bash
# Synthetic recovery (docs/calibration.md): targets made by micpdem itself at known parameters
# (impact.toml: contact modulus 4e6 Pa, restitution 0.6); `micpdem calibrate` must recover both
# within 5 % from a start outside +-50 % (8e6 Pa, 0.25). A second calibration is killed after a
# few evaluations and run again: it must end with the same evaluations and the same answer.
# Usage: calibrate_test.sh MICPDEM SOURCE_DIR
set -euo pipefail
micpdem=$1
here=$2/tests/cli/calibration
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP_WORK:-}" ] && trap - EXIT && echo "work: $work"
cd "$work"
cp "$here/impact.toml" .
"$micpdem" run impact.toml --out truth --quiet >truth.log 2>&1 || { cat truth.log; exit 1; }
python3 - "$here/impact_calibration.toml.in" <<'PY'
import json, sys
ke = json.load(open("truth/summary.json"))["final"]["kinetic_energy"]
rows = [l.split(",") for l in open("truth/history.csv").read().splitlines()[1:] if l]
header = open("truth/history.csv").readline().split(",")
t_col = 1
f_col = [i for i, h in enumerate(header) if h.startswith("floor_force_z")][0]
with open("measured_contact_force.csv", "w") as f:
    f.write("# synthetic: micpdem run impact.toml (contact_modulus 4e6 Pa, restitution 0.6)\n")
    f.write("time_s,floor_force_z_n\n")
    for r in rows:
        if 0.0445 <= float(r[t_col]) <= 0.0465:
            f.write(f"{r[t_col]},{r[f_col]}\n")
text = open(sys.argv[1]).read()
text = text.replace("@SCENARIO@", "impact.toml").replace("@KINETIC_ENERGY@", repr(ke))
text = text.replace("@KINETIC_ENERGY_TOLERANCE@", repr(0.02 * ke))
open("calibration.toml", "w").write(text)
PY

# Uninterrupted.
"$micpdem" calibrate calibration.toml --out full --jobs 2 >full.log 2>&1 || { cat full.log; exit 1; }

# Interrupted after 4 evaluations (the whole process group: calibrate and its runs), then resumed.
setsid "$micpdem" calibrate calibration.toml --out resumed --jobs 2 >first.log 2>&1 &
leader=$!
for _ in $(seq 1 600); do
  rows=$(grep -c '^[0-9]' resumed/evaluations.csv 2>/dev/null || true)
  [ "${rows:-0}" -ge 4 ] && break
  sleep 0.05
done
kill -KILL -- "-$leader" 2>/dev/null || true
wait "$leader" 2>/dev/null || true
[ -f resumed/calibration.json ] && { echo "the first calibration finished before it was killed"; exit 1; }
killed_rows=$(grep -c '^[0-9]' resumed/evaluations.csv)
"$micpdem" calibrate calibration.toml --out resumed --jobs 2 >second.log 2>&1 || { cat second.log; exit 1; }
grep -q "evaluation(s) in evaluations.csv" second.log

python3 - "$killed_rows" <<'PY'
import csv, json, sys
killed_rows = int(sys.argv[1])
full = json.load(open("full/calibration.json"))
resumed = json.load(open("resumed/calibration.json"))
truth = {"modulus": 4e6, "restitution": 0.6}
start = {p["name"]: p["start"] for p in full["parameters"]}
for name, value in truth.items():
    assert abs(start[name] / value - 1) > 0.5, f"start of {name} within +-50 %"
for p in full["parameters"]:
    error = p["best"] / truth[p["name"]] - 1
    print(f"{p['name']}: best {p['best']:.6g}, true {truth[p['name']]:.6g}, error {100 * error:+.3f} %")
    assert abs(error) < 0.05, f"{p['name']} not recovered within 5 %"
for a, b in zip(full["parameters"], resumed["parameters"]):
    assert a["best"] == b["best"], f"resumed best {b['best']} != uninterrupted {a['best']}"
assert full["best"]["objective"] == resumed["best"]["objective"]
assert full["evaluations"]["asked"] == resumed["evaluations"]["asked"]
rows = lambda f: [r for r in csv.reader(l for l in open(f) if not l.startswith("#"))][1:]
full_rows, resumed_rows = rows("full/evaluations.csv"), rows("resumed/evaluations.csv")
# Rows are appended as runs end (a batch in any order): compare them by index.
key = lambda r: (int(r[0]), r[1], r[2], r[3], r[4])  # index, phase, parameters, objective
assert sorted(map(key, full_rows)) == sorted(map(key, resumed_rows)), "evaluations differ"
print(f"killed after {killed_rows} evaluations; resumed run added {resumed['evaluations']['run_now']} "
      f"of {resumed['evaluations']['asked']}; same best values and evaluations")
assert resumed["evaluations"]["in_log_before"] == killed_rows
assert resumed["evaluations"]["run_now"] == len(full_rows) - killed_rows
PY
for f in full/calibration.json full/evaluations.csv full/best/impact/summary.json full/convergence.csv; do
  [ -s "$f" ] || { echo "missing $f"; exit 1; }
done
echo "calibrate_test: ok"

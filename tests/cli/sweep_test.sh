#!/usr/bin/env bash
# micpdem sweep on a tiny scenario (8 grains on a floor, 300 steps): case order and values in
# sweep.csv, case files that load on their own, file names relative to the sweep scenario, the
# same results with 1 and 3 jobs, a failing case recorded (exit 1) while the others run, bad
# sweeps rejected with one line and nothing written (exit 2), and `micpdem run` refusing [sweep].
set -u
micpdem="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mkdir -p "$work/scenarios/data" "$work/elsewhere"
printf '0 0 0.00098 0.001\n0.0021 0 0.00098 0.001\n0 0.0021 0.00098 0.001\n0.0021 0.0021 0.00098 0.001\n' \
  >"$work/scenarios/data/grains.txt"
cat >"$work/scenarios/base.toml" <<'TOML'
[simulation]
name = "tiny"
local_damping = 0.2
[stop]
max_steps = 300
[output]
particles_vtk = false
contacts_vtk = false
plots = false
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
friction_angle_deg = 30
[[particles]]
type = "file"
file = "data/grains.txt"
material = "sand"
velocity = [0.01, 0, 0]
[[particles]]
type = "lattice"
material = "sand"
lower = [0, 0, 0.005]
upper = [0.0021, 0.0021, 0.005]
radius = 0.001
spacing = 0.0021
[[wall]]
name = "floor"
type = "plane"
material = "sand"
point = [0, 0, 0]
TOML
sweep() { (cat "$work/scenarios/base.toml"; echo "[sweep]"; printf '%s\n' "$@") >"$work/scenarios/s.toml"; }

# 2 x 3 cases; the first key varies slowest; run from another folder (relative file names).
sweep '"material.sand.density" = [2000, 2650.5]' '"simulation.local_damping" = [0.1, 0.5, 0.9]'
(cd "$work/elsewhere" && "$micpdem" sweep ../scenarios/s.toml --out one --jobs 1 >log 2>&1) ||
  fail "sweep failed: $(cat "$work/elsewhere/log")"
(cd "$work/elsewhere" && "$micpdem" sweep ../scenarios/s.toml --out three --jobs 3 >/dev/null 2>&1) ||
  fail "sweep with 3 jobs failed"
python3 - "$work/elsewhere" <<'PY' || fail "sweep.csv / sweep.json content"
import csv, json, os, sys
root = sys.argv[1]
def table(name):
    return list(csv.DictReader(open(os.path.join(root, name, "sweep.csv"))))
one, three = table("one"), table("three")
expected = [(f, d) for f in ("2000", "2650.5") for d in ("0.1", "0.5", "0.9")]
got = [(r["material.sand.density"], r["simulation.local_damping"]) for r in one]
assert got == expected, got
assert [r["case"] for r in one] == [f"case_{i:03d}" for i in range(6)]
assert all(r["status"] == "completed" and r["exit_code"] == "0" and r["steps"] == "300" for r in one)
for a, b in zip(one, three):  # the same rows whatever the number of jobs (but the timings)
    a.pop("wall_seconds"); b.pop("wall_seconds")
    assert a == b, (a, b)
for r in one:
    s1 = json.load(open(os.path.join(root, "one", r["case"], "summary.json")))
    s3 = json.load(open(os.path.join(root, "three", r["case"], "summary.json")))
    assert s1["state_hash"] == s3["state_hash"], r["case"]
    p = s1["parameters"]
    assert p["materials"][0]["density"] == float(r["material.sand.density"])
    assert p["simulation"]["local_damping"] == float(r["simulation.local_damping"])
hashes = {json.load(open(os.path.join(root, "one", r["case"], "summary.json")))["state_hash"] for r in one}
assert len(hashes) == 6, "the swept values did not change the runs"
s = json.load(open(os.path.join(root, "one", "sweep.json")))
assert s["failed"] == 0 and [c["case"] for c in s["cases"]] == [r["case"] for r in one]
PY
# --resume keeps the completed cases of an earlier run (their files untouched) and runs the rest:
# case_001 lost its summary (as if the sweep had been cut short there) and is run again.
touch -d "2020-01-01" "$work/elsewhere/one/case_000/summary.json"
rm "$work/elsewhere/one/case_001/summary.json"
(cd "$work/elsewhere" && "$micpdem" sweep ../scenarios/s.toml --out one --jobs 1 --resume >resume.log 2>&1) ||
  fail "sweep --resume failed: $(cat "$work/elsewhere/resume.log")"
grep -q -- "--resume: 5 of 6 cases kept from the earlier run, 1 to run" "$work/elsewhere/resume.log" ||
  fail "resume did not keep 5 cases: $(cat "$work/elsewhere/resume.log")"
[ "$(stat -c %Y "$work/elsewhere/one/case_000/summary.json")" = "$(date -d 2020-01-01 +%s)" ] ||
  fail "resume rewrote a kept case"
python3 - "$work/elsewhere" <<'PY' || fail "resumed sweep.csv differs from the uninterrupted one"
import csv, os, sys
root = sys.argv[1]
def rows(name):
    out = []
    for r in csv.DictReader(open(os.path.join(root, name, "sweep.csv"))):
        r.pop("wall_seconds")
        out.append(r)
    return out
assert rows("one") == rows("three"), (rows("one"), rows("three"))
PY
"$micpdem" sweep "$work/scenarios/s.toml" --out "$work/elsewhere/one" --resume --max-steps 10 >/dev/null 2>"$work/stderr" &&
  fail "--resume with --max-steps accepted"
[ "$(wc -l <"$work/stderr")" -eq 1 ] && grep -q "resume with --max-steps" "$work/stderr" ||
  fail "--resume with --max-steps: $(cat "$work/stderr")"

# A case file runs on its own and gives the same state as in the sweep.
"$micpdem" run "$work/elsewhere/one/case_004/scenario.toml" --out "$work/alone" --quiet >/dev/null 2>&1 ||
  fail "a case scenario does not run alone"
python3 -c "import json,sys; a=json.load(open(sys.argv[1]));b=json.load(open(sys.argv[2])); assert a['state_hash']==b['state_hash']" \
  "$work/alone/summary.json" "$work/elsewhere/one/case_004/summary.json" || fail "case alone differs"

# A case that fails at run time (time step above the critical one) is recorded; the rest run.
sweep '"simulation.time_step" = [1e-5, 1.0, 2e-5]'
"$micpdem" sweep "$work/scenarios/s.toml" --out "$work/failing" --jobs 2 >/dev/null 2>"$work/stderr"
code=$?
[ "$code" -eq 1 ] || fail "exit code $code with a failing case (expected 1)"
python3 - "$work/failing/sweep.csv" <<'PY' || fail "failed case not recorded: $(cat "$work/failing/sweep.csv")"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["status"] for r in rows] == ["completed", "failed", "completed"], rows
assert rows[1]["exit_code"] == "2", rows[1]
PY

# Bad sweeps: one line naming the file and the key, exit 2, nothing written.
check_bad() {
  local what="$1" fragment="$2"
  shift 2
  sweep "$@"
  "$micpdem" sweep "$work/scenarios/s.toml" --out "$work/bad" >/dev/null 2>"$work/stderr"
  code=$?
  [ "$code" -eq 2 ] || fail "$what: exit code $code (expected 2)"
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "$what: expected one line, got: $(cat "$work/stderr")"
  grep -q "s.toml" "$work/stderr" || fail "$what: file not named: $(cat "$work/stderr")"
  grep -qF "$fragment" "$work/stderr" || fail "$what: '$fragment' not in: $(cat "$work/stderr")"
  [ ! -e "$work/bad" ] || fail "$what: the output folder was created"
}
check_bad "unknown key" "unknown key 'dampng'" '"simulation.dampng" = [0.1, 0.2]'
check_bad "empty list" "must list at least one value" '"simulation.local_damping" = []'
check_bad "type mismatch" "must be a number in [0, 90)" '"material.0.friction_angle_deg" = [10, "steep"]'
check_bad "index out of range" "must be an index 0-0 or a name (sand)" '"material.1.friction_angle_deg" = [10]'
check_bad "not a list" "must be an array of the values" '"simulation.local_damping" = 0.3'
check_bad "bad combination" "case 3 (particles.1.radius = 0.00105, particles.1.spacing = 0.00205)" '"particles.1.radius" = [0.001, 0.00105]' '"particles.1.spacing" = [0.0021, 0.00205]'

# micpdem run refuses a scenario with [sweep] and says what to use.
sweep '"simulation.local_damping" = [0.1]'
"$micpdem" run "$work/scenarios/s.toml" --out "$work/run" >/dev/null 2>"$work/stderr" && fail "run accepted [sweep]"
grep -q "micpdem sweep" "$work/stderr" || fail "run does not point to micpdem sweep: $(cat "$work/stderr")"
[ ! -e "$work/run" ] || fail "run wrote its output folder"
echo "sweep_test: ok"

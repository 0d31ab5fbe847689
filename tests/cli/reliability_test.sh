#!/usr/bin/env bash
# Nothing silent (issue "Nothing lost, nothing silent"): usage errors are one line with exit code 2
# and write nothing; outputs stay inside --out; a state that no physics makes (non-finite, grains
# shot through the floor) fails the run with exit 1 and a named health check; an overflowing
# stiffness is refused; SIGTERM stops the run with its results and status "interrupted".
# Usage: reliability_test.sh MICPDEM
set -u
micpdem="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cat >"$work/ok.toml" <<'TOML'
[simulation]
gravity = [0, 0, -9.81]
[stop]
max_time = 0.05
[output]
history_interval = 50
particles_vtk = false
contacts_vtk = false
plots = false
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
[[particles]]
type = "lattice"
material = "sand"
lower = [0, 0, 0.002]
upper = [0.008, 0.008, 0.006]
spacing = 0.0025
radius = 0.001
[[wall]]
name = "floor"
type = "plane"
point = [0, 0, 0]
material = "sand"
TOML

# One line, exit 2, no --out folder.
usage_error() {  # $1: description, then the command's arguments
  local what="$1"; shift
  "$micpdem" "$@" >"$work/stdout" 2>"$work/stderr"
  local code=$?
  [ "$code" -eq 2 ] || fail "$what: exit code $code, expected 2 ($(cat "$work/stderr"))"
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "$what: expected one line, got: $(cat "$work/stderr")"
  [ ! -e "$work/out" ] || fail "$what: the output folder was created"
}
usage_error "negative --max-steps" run "$work/ok.toml" --out "$work/out" --max-steps -1
grep -q "max-steps" "$work/stderr" || fail "max-steps not named: $(cat "$work/stderr")"
usage_error "zero --max-steps" run "$work/ok.toml" --out "$work/out" --max-steps 0
usage_error "too many threads" run "$work/ok.toml" --out "$work/out" --threads 10000
grep -q "oversubscribe" "$work/stderr" || fail "no hint at --oversubscribe: $(cat "$work/stderr")"
usage_error "unknown option" run "$work/ok.toml" --out "$work/out" --bogus
usage_error "missing --out" run "$work/ok.toml"
usage_error "no subcommand"

# [sample] save must stay in the output folder.
for save in '../../escaped.txt' '/tmp/escaped.txt' 'sub/packing.txt' '..'; do
  sed "s|^\[simulation\]|[sample]\nmaterial = \"sand\"\nshape = \"cylinder\"\ndiameter = 0.006\nheight = 0.006\nporosity = 0.45\nsave = \"$save\"\n[sample.distribution]\ntype = \"mono\"\ndiameter = 0.001\n[simulation]|" \
    "$work/ok.toml" >"$work/save.toml"
  usage_error "save = $save" run "$work/save.toml" --out "$work/out"
  grep -q "key 'save'" "$work/stderr" || fail "save = $save: key not named: $(cat "$work/stderr")"
done

# An overflowing contact stiffness is refused before anything runs.
sed 's/contact_modulus = 1e7/contact_modulus = 1e160/' "$work/ok.toml" >"$work/stiff.toml"
usage_error "contact_modulus 1e160" run "$work/stiff.toml" --out "$work/out"
grep -q "overflow" "$work/stderr" || fail "overflow not named: $(cat "$work/stderr")"

# Grains at 1e4 m/s tunnel through the floor: the speed check fails the run.
sed 's/^radius = 0.001/radius = 0.001\nvelocity = [0, 0, -1e4]/' "$work/ok.toml" >"$work/fast.toml"
"$micpdem" run "$work/fast.toml" --out "$work/fast" --quiet >/dev/null 2>"$work/stderr"
code=$?
[ "$code" -eq 1 ] || fail "shot grains: exit code $code, expected 1"
python3 - "$work/fast/summary.json" speed <<'PY' || fail "shot grains: summary"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "failed", s["status"]
assert s["failed_health_check"] == sys.argv[2], s.get("failed_health_check")
assert "particle" in s["error"], s["error"]
PY

# A density of 1e300 gives a step that blows the state up: it must not end "completed".
sed 's/density = 2650.0/density = 1e300/' "$work/ok.toml" >"$work/heavy.toml"
"$micpdem" run "$work/heavy.toml" --out "$work/heavy" --quiet >/dev/null 2>"$work/stderr"
code=$?
[ "$code" -eq 1 ] || fail "density 1e300: exit code $code, expected 1 ($(cat "$work/stderr"))"
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['status']=='failed', s['status']" \
  "$work/heavy/summary.json" || fail "density 1e300: status"

# A folder that holds another run's results is refused (one line, exit 2, nothing touched);
# --overwrite deletes that run's files, and only them.
sed 's/particles_vtk = false/particles_vtk = true/' "$work/ok.toml" >"$work/vtk.toml"
"$micpdem" run "$work/vtk.toml" --out "$work/again" --quiet >/dev/null 2>&1 || fail "first run"
echo "mine" >"$work/again/notes.txt"
ls -l --time-style=full-iso "$work/again" >"$work/before"
"$micpdem" run "$work/ok.toml" --out "$work/again" >/dev/null 2>"$work/stderr"
code=$?
[ "$code" -eq 2 ] || fail "rerun into a result folder: exit code $code, expected 2"
[ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "rerun: expected one line, got: $(cat "$work/stderr")"
grep -q -- "--overwrite" "$work/stderr" || fail "rerun: no hint at --overwrite: $(cat "$work/stderr")"
ls -l --time-style=full-iso "$work/again" | cmp -s - "$work/before" || fail "rerun touched the folder"
ls "$work/again"/particles_*.vtu >/dev/null 2>&1 || fail "first run wrote no particles_*.vtu"
"$micpdem" run "$work/ok.toml" --out "$work/again" --overwrite --quiet >/dev/null 2>"$work/stderr" ||
  fail "--overwrite: $(cat "$work/stderr")"
[ "$(cat "$work/again/notes.txt")" = "mine" ] || fail "--overwrite deleted a file it did not write"
! ls "$work/again"/particles_*.vtu >/dev/null 2>&1 || fail "--overwrite left the old snapshots"
grep -qx "summary.json" "$work/again/run_files.txt" || fail "run_files.txt lacks summary.json"
! grep -qx "notes.txt" "$work/again/run_files.txt" || fail "run_files.txt lists a user's file"
# A folder with only a user's files (a sweep case's scenario.toml, a log) is fine.
mkdir "$work/fresh" && echo x >"$work/fresh/log.txt"
"$micpdem" run "$work/ok.toml" --out "$work/fresh" --quiet >/dev/null 2>&1 || fail "folder with a log"

# Names become history.csv columns: a comma (or newline) in a wall or material name is refused.
sed 's/name = "floor"/name = "floor,x"/' "$work/ok.toml" >"$work/comma.toml"
usage_error "wall name with a comma" run "$work/comma.toml" --out "$work/out"
grep -q "key 'name'" "$work/stderr" || fail "comma: key not named: $(cat "$work/stderr")"
sed 's/name = "sand"/name = "sand\\nx"/; s/material = "sand"/material = "sand\\nx"/' "$work/ok.toml" \
  >"$work/newline.toml"
usage_error "material name with a newline" run "$work/newline.toml" --out "$work/out"
# Found by the fuzz test: a newline inside any quoted value made the error two lines.
sed 's|^\[simulation\]|[sample]\nmaterial = "sand"\nshape = "a\\nb"\n[simulation]|' "$work/ok.toml" \
  >"$work/shape.toml"
usage_error "[sample] shape with a newline" run "$work/shape.toml" --out "$work/out"

# The lab tests' walls are resolved at load: a wrong name is exit 2 with nothing written, in
# run, check and the sweep's check of its cases.
wall_error() {  # $1: description, $2: table text appended to ok.toml
  { cat "$work/ok.toml"; printf '%b\n' "$2"; } >"$work/lab.toml"
  usage_error "$1" run "$work/lab.toml" --out "$work/out"
  grep -q "no wall has that name\|platen must face" "$work/stderr" || fail "$1: $(cat "$work/stderr")"
  usage_error "$1 (check)" check "$work/lab.toml"
  { cat "$work/lab.toml"; printf '[sweep]\n"simulation.local_damping" = [0.1, 0.2]\n'; } \
    >"$work/lab_sweep.toml"
  usage_error "$1 (sweep)" sweep "$work/lab_sweep.toml" --out "$work/out"
}
wall_error "compression top" '[compression]\ntop = "platen"\nbottom = "floor"'
wall_error "compression remove_at_start" \
  '[[wall]]\nname = "platen"\ntype = "plane"\npoint = [0, 0, 0.01]\nnormal = [0, 0, -1]\nmaterial = "sand"\n[compression]\nremove_at_start = ["mould"]'
wall_error "triaxial bottom facing down" \
  '[[wall]]\nname = "platen"\ntype = "plane"\npoint = [0, 0, 0.01]\nnormal = [0, 0, -1]\nmaterial = "sand"\n[triaxial]\nbottom = "platen"\nconfining_pressure = 1e4'
wall_error "heap floor" '[[wall]]\nname = "mould"\ntype = "cylinder"\nbase_center = [0, 0, 0]\nradius = 0.01\nheight = 0.01\nmaterial = "sand"\n[heap]\nfloor = "ground"'

# micpdem check: the resolved parameters, the time step and the steps; writes nothing.
mkdir "$work/checkdir"
(cd "$work/checkdir" && "$micpdem" check "$work/ok.toml" >"$work/check.out" 2>"$work/stderr") ||
  fail "check of a valid scenario: $(cat "$work/stderr")"
[ -z "$(ls -A "$work/checkdir")" ] || fail "check wrote files"
grep -q "critical time step" "$work/check.out" || fail "check: no critical time step"
grep -q "steps: at most about 5003" "$work/check.out" || fail "check: steps: $(cat "$work/check.out")"
usage_error "check of a bad scenario" check "$work/stiff.toml"
usage_error "check of a missing file" check "$work/missing.toml"

# Particle files: overlapping spheres warn (worst pair, relative to the smaller radius), above
# max_overlap (default 0.5) or duplicated they are an error; a clump's members may overlap.
sed '/^\[\[particles\]\]/,$d' "$work/ok.toml" >"$work/file.toml"
printf '[[particles]]\ntype = "file"\nfile = "spheres.txt"\nmaterial = "sand"\n' >>"$work/file.toml"
printf '0 0 0.002 0.001\n0.0017 0 0.002 0.001\n0.01 0 0.002 0.001\n' >"$work/spheres.txt"
"$micpdem" check "$work/file.toml" >/dev/null 2>"$work/stderr" || fail "overlap 0.3: refused"
grep -q "warning: .*spheres.txt:2: .* line 1 by 0.3 of the smaller radius" "$work/stderr" ||
  fail "overlap 0.3: no warning: $(cat "$work/stderr")"
printf '0 0 0.002 0.001\n0.0013 0 0.002 0.001\n' >"$work/spheres.txt"
usage_error "overlap 0.7" run "$work/file.toml" --out "$work/out"
grep -q "max_overlap" "$work/stderr" || fail "overlap 0.7: $(cat "$work/stderr")"
sed 's/^file = "spheres.txt"/file = "spheres.txt"\nmax_overlap = 0.8/' "$work/file.toml" \
  >"$work/file_08.toml"
"$micpdem" check "$work/file_08.toml" >/dev/null 2>&1 || fail "max_overlap = 0.8 not applied"
printf '0 0 0.002 0.001\n0.01 0 0.002 0.001\n0 0 0.002 0.001\n' >"$work/spheres.txt"
usage_error "duplicated sphere" run "$work/file.toml" --out "$work/out"
grep -q "spheres.txt:3: the sphere duplicates the one on line 1" "$work/stderr" ||
  fail "duplicate: $(cat "$work/stderr")"
printf '0 0 0.002 0.001 1\n0.0005 0 0.002 0.001 1\n' >"$work/spheres.txt"
"$micpdem" check "$work/file.toml" >/dev/null 2>"$work/stderr" || fail "a clump refused"
[ ! -s "$work/stderr" ] || fail "a clump's members warned: $(cat "$work/stderr")"

# Caps: lattice sites (counted without overflow) and sweep cases.
sed 's/upper = \[0.008, 0.008, 0.006\]/upper = [1e30, 1e30, 1e30]/' "$work/ok.toml" >"$work/huge.toml"
usage_error "1e97 lattice sites" run "$work/huge.toml" --out "$work/out"
grep -q "lattice sites" "$work/stderr" || fail "lattice cap: $(cat "$work/stderr")"
{ cat "$work/ok.toml"; echo '[sweep]'; for k in density contact_modulus stiffness_ratio; do
  echo "\"material.0.$k\" = [$(seq -s, 1 30)]"; done; } >"$work/many.toml"
usage_error "27000 sweep cases" sweep "$work/many.toml" --out "$work/out"
grep -q "at most 10000 cases" "$work/stderr" || fail "sweep cap: $(cat "$work/stderr")"

# history.csv is streamed (appended at each snapshot): the same bytes as when written at once.
sed 's/history_interval = 50/history_interval = 50\nsnapshot_interval = 700/' "$work/ok.toml" \
  >"$work/streamed.toml"
"$micpdem" run "$work/streamed.toml" --out "$work/streamed" --quiet >/dev/null 2>&1 || fail "streamed"
cmp -s "$work/streamed/history.csv" "$work/again/history.csv" ||
  fail "history.csv streamed at snapshots differs from the one written at the end"

# SIGTERM: the run stops at the end of a step and writes its results.
sed 's/max_time = 0.05/max_time = 1000/' "$work/ok.toml" >"$work/long.toml"
"$micpdem" run "$work/long.toml" --out "$work/long" --quiet >/dev/null 2>"$work/stderr" &
pid=$!
for _ in $(seq 1 100); do [ -e "$work/long/particles.pvd" ] || [ -e "$work/long" ] && break; sleep 0.1; done
sleep 1
kill -TERM "$pid"
wait "$pid"
code=$?
[ "$code" -eq 143 ] || fail "SIGTERM: exit code $code, expected 143 ($(cat "$work/stderr"))"
python3 - "$work/long" <<'PY' || fail "SIGTERM: results"
import json, os, sys
s = json.load(open(os.path.join(sys.argv[1], "summary.json")))
assert s["status"] == "interrupted", s["status"]
assert s["stop_reason"] == "interrupted by SIGTERM", s["stop_reason"]
rows = open(os.path.join(sys.argv[1], "history.csv")).read().splitlines()
assert len(rows) > 2, len(rows)
assert os.path.getsize(os.path.join(sys.argv[1], "checkpoint.bin")) > 0
assert s["checkpoint"]["step"] == s["steps"], (s["checkpoint"], s["steps"])
PY

# Energy from nowhere: a bonded cluster at about 0.9 x the bonds' estimated critical time step
# (bonds made at a gap start in tension) blows up and reaches NaN by step 100. The energy check
# stops it at step 4; with that check only warning, non_finite fails it at step 100.
cat >"$work/unstable.toml" <<'TOML'
[simulation]
gravity = [0, 0, 0]
time_step = 3e-5
allow_time_step_above_critical = true
[stop]
max_steps = 2000
[output]
particles_vtk = false
contacts_vtk = false
plots = false
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
[[particles]]
type = "lattice"
material = "sand"
lower = [0, 0, 0]
upper = [0.0041, 0.0041, 0.0041]
spacing = 0.00205
jitter = 0.00002
radius = 0.001
[bonds]
parameters = "explicit"
normal_cohesion = 1e300
shear_cohesion = 1e300
contact_modulus = 1e7
stiffness_ratio = 0.3
interaction_distance_factor = 1.1
reference = "yade"
TOML
failed_check() {  # $1 result folder: prints "check steps"
  python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print(s.get("failed_health_check"), s["steps"])' "$1/summary.json"
}
"$micpdem" run "$work/unstable.toml" --out "$work/unstable" --quiet >/dev/null 2>"$work/stderr"
code=$?
[ "$code" -eq 1 ] || fail "unstable cluster: exit code $code, expected 1"
read -r check_e steps_e < <(failed_check "$work/unstable")
[ "$check_e" = "energy" ] || fail "unstable cluster: failed by '$check_e', expected energy"
grep -q "health check 'energy': step $steps_e: the grains gained" "$work/stderr" ||
  fail "unstable cluster: message: $(cat "$work/stderr")"
sed 's/^allow_time_step_above_critical = true/&\nhealth_warn_only = ["energy"]/' "$work/unstable.toml" \
  >"$work/unstable_warn.toml"
"$micpdem" run "$work/unstable_warn.toml" --out "$work/unstable_warn" --quiet >/dev/null 2>"$work/stderr"
code=$?
[ "$code" -eq 1 ] || fail "unstable cluster, energy warning: exit code $code, expected 1"
read -r check_n steps_n < <(failed_check "$work/unstable_warn")
[ "$check_n" = "non_finite" ] || fail "unstable cluster, energy warning: failed by '$check_n'"
grep -q "warning: health check 'energy'" "$work/stderr" || fail "unstable cluster: no energy warning"
[ "$steps_e" -lt "$steps_n" ] ||
  fail "the energy check (step $steps_e) was not earlier than non_finite (step $steps_n)"
echo "reliability_test: ok"

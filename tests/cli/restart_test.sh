#!/usr/bin/env bash
# Checkpoint and restart (docs/reliability.md): a run stopped after a checkpoint and continued with
# --resume ends in the same state hash, history.csv, lab-test CSVs, crack list and set of files as
# the run that never stopped: a bonded UCS with damage maps, a triaxial test on a sample with
# clumps and a heap, at 1 and 2 threads, resumed once, twice and on another thread count; SIGTERM
# writes a checkpoint that resumes the same way. Checkpoints that do not belong to the run
# (another scenario, another micpdem, damaged, cut, missing) are refused with one line and exit
# code 2, and the folder is left as it was.
# Usage: restart_test.sh MICPDEM TESTS_CLI_DIR [CASE...]   (cases: ucs triaxial heap refusals signal)
set -u
micpdem="$1"
cli="$2"
shift 2
cases="${*:-ucs triaxial heap refusals signal}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

hash_of() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["state_hash"])' "$1/summary.json"; }
field_of() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d.get(sys.argv[2]))' "$1/summary.json" "$2"; }

# $1 scenario (copied), $2 lines to put into [output]; writes $work/NAME.toml
with_output() {  # $1 source, $2 target, $3... lines for [output]
  local src="$1" dst="$2"; shift 2
  cp "$src" "$dst"
  local lines
  lines=$(printf '%s\n' "$@")
  python3 - "$dst" "$lines" <<'PY'
import re, sys
path, lines = sys.argv[1], sys.argv[2]
text = open(path).read()
if re.search(r'^\[output\]\s*$', text, re.M):
    text = re.sub(r'^\[output\]\s*$', '[output]\n' + lines, text, count=1, flags=re.M)
else:
    text += '\n[output]\n' + lines + '\n'
open(path, 'w').write(text)
PY
}

run() {  # $1 out folder, then arguments after the scenario; scenario in $scenario
  local out="$1"; shift
  # --oversubscribe: 2 threads also on a one-core machine (the bits do not depend on it).
  "$micpdem" run "$scenario" --out "$out" --quiet --oversubscribe "$@" >"$out.stdout" 2>"$out.stderr"
  echo $?
}

# Same results: state hash, every CSV, the file names.
same_results() {  # $1 reference, $2 resumed, $3 description
  local ref="$1" got="$2" what="$3"
  [ "$(hash_of "$ref")" = "$(hash_of "$got")" ] ||
    fail "$what: state hash $(hash_of "$got") != uninterrupted $(hash_of "$ref")"
  for f in "$ref"/*.csv; do
    cmp -s "$f" "$got/$(basename "$f")" || fail "$what: $(basename "$f") differs from the uninterrupted run's"
  done
  # checkpoint.bin aside: the run that was not stopped writes one only with checkpoint keys.
  local listing='ls | grep -v "^checkpoint.bin$"'
  diff <(cd "$ref" && eval "$listing") <(cd "$got" && eval "$listing") >/dev/null ||
    fail "$what: other files than the uninterrupted run: $(diff <(cd "$ref" && eval "$listing") <(cd "$got" && eval "$listing") | tr '\n' ' ')"
}

# One scenario: uninterrupted to N steps on 1 thread; stopped at M (last checkpoint at C's
# multiple) on T1 threads and resumed on T2; stopped at M1, resumed to M2 on 2 threads, then to N.
restart_case() {  # $1 name, $2 N, $3 M, $4 M1, $5 M2
  local name="$1" n="$2" m="$3" m1="$4" m2="$5"
  local rc
  rc=$(run "$work/$name-ref" --max-steps "$n")
  [ "$rc" -eq 0 ] || fail "$name: the uninterrupted run exited $rc: $(tail -2 "$work/$name-ref.stderr")"
  [ -f "$work/$name-ref/checkpoint.bin" ] || fail "$name: no checkpoint.bin written"
  for threads in "1 1" "1 2" "2 1" "2 2"; do
    set -- $threads
    local out="$work/$name-once-$1-$2"
    rc=$(run "$out" --max-steps "$m" --threads "$1")
    [ "$rc" -eq 0 ] || fail "$name: the first part exited $rc: $(tail -2 "$out.stderr")"
    rc=$(run "$out" --resume --max-steps "$n" --threads "$2")
    [ "$rc" -eq 0 ] || fail "$name: the resumed run exited $rc: $(tail -2 "$out.stderr")"
    grep -q "resumed from checkpoint.bin at step" "$out.stdout" || fail "$name: no resume line"
    # A [sample] is built from the packing in the checkpoint, not packed again.
    if grep -q '^\[sample\]' "$scenario"; then
      grep -q "packing from the checkpoint, not packed again" "$out.stdout" ||
        fail "$name: the resume packed the [sample] again"
    fi
    [ "$(field_of "$out" resumes)" = "1" ] || fail "$name: summary resumes != 1"
    same_results "$work/$name-ref" "$out" "$name resumed once ($1 then $2 threads)"
  done
  local out="$work/$name-twice"
  rc=$(run "$out" --max-steps "$m1")
  [ "$rc" -eq 0 ] || fail "$name: twice, first part exited $rc"
  rc=$(run "$out" --resume --max-steps "$m2" --threads 2)
  [ "$rc" -eq 0 ] || fail "$name: twice, second part exited $rc: $(tail -2 "$out.stderr")"
  rc=$(run "$out" --resume --max-steps "$n")
  [ "$rc" -eq 0 ] || fail "$name: twice, third part exited $rc: $(tail -2 "$out.stderr")"
  [ "$(field_of "$out" resumes)" = "2" ] || fail "$name: summary resumes != 2"
  same_results "$work/$name-ref" "$out" "$name resumed twice"
  echo "ok: $name"
}

for c in $cases; do
  case "$c" in
    ucs)
      # Bonded UCS with damage maps: bonds at t = 0, loading from 0.01 s; checkpoints before and
      # after the damage reference (the first compression row).
      scenario="$work/ucs.toml"
      with_output "$cli/ucs_damage_small.toml" "$scenario" "checkpoint_interval = 1500" \
        "history_interval = 100" "plots = false" "particles_vtk = true" "contacts_vtk = false"
      sed -i 's/^snapshot_interval = 20000/snapshot_interval = 1000/' "$scenario"
      restart_case ucs 6000 5200 2000 4600
      ;;
    triaxial)
      # Triaxial on a packed sample with dyads: checkpoints in the consolidation (servo and
      # membrane; steps 3500 and 5600) and in the shearing, which starts at about step 8200 (8400).
      scenario="$work/triaxial.toml"
      with_output "$cli/triaxial_small.toml" "$scenario" "checkpoint_interval = 700" \
        "history_interval = 50" "plots = false" "particles_vtk = false" "contacts_vtk = false"
      cat >>"$scenario" <<'TOML'
[sample.clumps]
fraction = 0.3
kind = "dyad"
[sample.packing]
growth_steps = 2000
max_relaxation_steps = 3000
TOML
      restart_case triaxial 9000 8700 4000 6000
      ;;
    heap)
      # A small heap: settle in the mould, lift it, rest with profile fits.
      scenario="$work/heap.toml"
      cat >"$scenario" <<'TOML'
[simulation]
name = "heap-restart"
seed = 3
gravity = [0, 0, -9.81]
local_damping = 0.3
[[material]]
name = "sand"
density = 2600.0
contact_modulus = 2e6
stiffness_ratio = 0.3
friction_angle_deg = 30
rolling_stiffness_coefficient = 0.5
rolling_friction_coefficient = 0.05
[sample]
material = "sand"
shape = "cylinder"
diameter = 0.012
height = 0.02
porosity = 0.42
[sample.distribution]
type = "uniform"
min_diameter = 1.2e-3
max_diameter = 1.8e-3
[sample.packing]
growth_steps = 2000
max_relaxation_steps = 3000
[heap]
mould = "mould"
remove_at_start = ["top"]
settle_min_time = 0.005
settle_max_time = 0.01
lift_speed = 3.0
rest_unbalanced_force = 0.3
measure_interval = 0.005
[output]
history_interval = 50
snapshot_interval = 600
checkpoint_interval = 400
particles_vtk = true
contacts_vtk = false
plots = false
TOML
      # Checkpoints while the mould is lifted (steps 1000-1500), in the rest phase and between its
      # profile measurements.
      restart_case heap 6000 5300 1300 3300
      ;;
    refusals)
      scenario="$work/small.toml"
      cat >"$scenario" <<'TOML'
[simulation]
gravity = [0, 0, -9.81]
[stop]
max_steps = 400
[output]
history_interval = 50
checkpoint_interval = 100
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
      out="$work/small"
      [ "$(run "$out" --max-steps 250)" -eq 0 ] || fail "refusals: the run failed"
      [ -f "$out/checkpoint.bin" ] || fail "refusals: no checkpoint"
      snapshot_folder() { (cd "$out" && find . -type f -exec sha1sum {} + | sort); }
      before=$(snapshot_folder)
      refused() {  # $1 description, $2 expected text, then extra arguments
        local what="$1" text="$2"; shift 2
        local s="${scenario_override:-$scenario}"
        "$micpdem" run "$s" --out "$out" --quiet "$@" >"$work/stdout" 2>"$work/stderr"
        local rc=$?
        [ "$rc" -eq 2 ] || fail "$what: exit code $rc, expected 2 ($(cat "$work/stderr"))"
        [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "$what: expected one line: $(cat "$work/stderr")"
        grep -q -- "$text" "$work/stderr" || fail "$what: no '$text' in: $(cat "$work/stderr")"
        [ "$(snapshot_folder)" = "$before" ] || fail "$what: the result folder changed"
      }
      cp "$out/checkpoint.bin" "$work/good.bin"
      restore() { cp "$work/good.bin" "$out/checkpoint.bin"; before=$(snapshot_folder); }
      # Another scenario: the same file with one value changed.
      sed 's/contact_modulus = 1e7/contact_modulus = 2e7/' "$scenario" >"$work/other.toml"
      scenario_override="$work/other.toml" refused "another scenario" "another scenario" --resume
      refused "--resume with --overwrite" "exclude each other" --resume --overwrite
      # The same file with a --set override is another scenario too.
      refused "a --set override" "another scenario" --resume --set simulation.local_damping=0.2
      # Another micpdem: the version string in the header (after magic, format, length).
      python3 - "$out/checkpoint.bin" <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, 'rb').read())
n = int.from_bytes(b[12:20], 'little'); b[20] = ord('9') if b[20] != ord('9') else ord('8')
open(p, 'wb').write(b)
PY
      before=$(snapshot_folder)
      refused "another version" "written by micpdem" --resume
      restore
      python3 - "$out/checkpoint.bin" <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, 'rb').read()); b[8] = 7
open(p, 'wb').write(b)
PY
      before=$(snapshot_folder)
      refused "another format" "format 7" --resume
      restore
      python3 - "$out/checkpoint.bin" <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, 'rb').read()); b[len(b) // 2] ^= 0x40
open(p, 'wb').write(b)
PY
      before=$(snapshot_folder)
      refused "a flipped byte" "damaged" --resume
      restore
      head -c 300 "$work/good.bin" >"$out/checkpoint.bin"
      before=$(snapshot_folder)
      refused "a cut checkpoint" "damaged" --resume
      printf 'not a checkpoint' >"$out/checkpoint.bin"
      before=$(snapshot_folder)
      refused "not a checkpoint" "not a micpdem checkpoint" --resume
      rm "$out/checkpoint.bin"
      before=$(snapshot_folder)
      refused "no checkpoint" "no checkpoint to resume from" --resume
      # A history.csv shorter than at the checkpoint is not this run's.
      cp "$work/good.bin" "$out/checkpoint.bin"
      head -c 100 "$out/history.csv" >"$work/h" && cp "$work/h" "$out/history.csv"
      before=$(snapshot_folder)
      refused "a cut history" "history.csv is shorter" --resume
      # Bad keys.
      for bad in 'checkpoint_interval = -1' 'checkpoint_interval = 1.5' \
                 'checkpoint_wall_minutes = -2' 'checkpoint_wall_minutes = "often"'; do
        sed "s/^checkpoint_interval = 100/$bad/" "$scenario" >"$work/bad.toml"
        "$micpdem" run "$work/bad.toml" --out "$work/bad-out" >"$work/stdout" 2>"$work/stderr"
        rc=$?
        [ "$rc" -eq 2 ] || fail "bad key '$bad': exit code $rc"
        [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "bad key '$bad': not one line"
        grep -q "\[output\] key 'checkpoint_" "$work/stderr" || fail "bad key '$bad': $(cat "$work/stderr")"
        [ ! -e "$work/bad-out" ] || fail "bad key '$bad': wrote the folder"
      done
      # Wall-clock checkpoints: every 0.0005 min (30 ms) in a run of a few hundred ms.
      sed "s/^checkpoint_interval = 100/checkpoint_wall_minutes = 0.0005/" "$scenario" >"$work/wall.toml"
      "$micpdem" run "$work/wall.toml" --out "$work/wall" --quiet --max-steps 100000 >/dev/null 2>&1 ||
        fail "wall-clock checkpoints: the run failed"
      [ -f "$work/wall/checkpoint.bin" ] || fail "wall-clock checkpoints: none written"
      echo "ok: refusals"
      ;;
    signal)
      # SIGTERM mid-run (a triaxial test of a few seconds, no checkpoint keys): exit 143, a
      # checkpoint, and a resume on 2 threads that ends as the run that was not stopped.
      scenario="$work/triaxial-signal.toml"
      with_output "$cli/triaxial_small.toml" "$scenario" "history_interval = 50" \
        "plots = false" "particles_vtk = false" "contacts_vtk = false"
      rc=$(run "$work/sig-ref" --max-steps 20000)
      [ "$rc" -eq 0 ] || fail "signal: the uninterrupted run exited $rc"
      "$micpdem" run "$scenario" --out "$work/sig" --quiet --max-steps 20000 >/dev/null 2>"$work/sig.stderr" &
      pid=$!
      # The sample is written once it is packed (a sanitizer build packs many times slower).
      for _ in $(seq 1200); do [ -f "$work/sig/grading.csv" ] && break; sleep 0.1; done
      sleep 1
      kill -TERM "$pid"
      wait "$pid"
      rc=$?
      [ "$rc" -eq 143 ] || fail "signal: exit code $rc, expected 143 (did it end before the signal?)"
      [ "$(field_of "$work/sig" status)" = "interrupted" ] || fail "signal: status not interrupted"
      [ -f "$work/sig/checkpoint.bin" ] || fail "signal: no checkpoint written"
      rc=$(run "$work/sig" --resume --max-steps 20000 --threads 2)
      [ "$rc" -eq 0 ] || fail "signal: the resumed run exited $rc: $(tail -2 "$work/sig.stderr")"
      [ "$(field_of "$work/sig" status)" = "completed" ] || fail "signal: resumed status not completed"
      same_results "$work/sig-ref" "$work/sig" "resumed after SIGTERM"
      echo "ok: signal"
      ;;
    *) fail "unknown case $c" ;;
  esac
done
echo "restart: all passed"

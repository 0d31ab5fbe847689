#!/usr/bin/env bash
# Runs a shipped example end to end and checks its outputs. Usage: example_test.sh MICPDEM EXAMPLE
# [extra micpdem options]. For a bonded example it also checks that cracks.csv exists and that the
# broken-bond count in history.csv never decreases.
set -u
micpdem="$1"
example="$2"
shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$micpdem" run "$example" --out "$out" --quiet "$@" >"$out/stdout" 2>"$out/stderr" || {
  echo "FAIL: $example exited non-zero"; cat "$out/stderr"; exit 1; }
python3 - "$out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
assert s["status"] == "completed", s
for f in ["history.csv", "final_particles.txt", "particles.pvd", "contacts.pvd"]:
    assert os.path.exists(os.path.join(out, f)), f
rows = list(csv.DictReader(open(os.path.join(out, "history.csv"))))
assert len(rows) > 1
if "bonds" in s:
    assert s["bonds"]["created"] > 0, s["bonds"]
    assert os.path.exists(os.path.join(out, "cracks.csv"))
    broken = [int(r["broken_bonds [-]"]) for r in rows]
    assert all(b <= a for b, a in zip(broken, broken[1:])), "broken-bond count decreased"
    assert broken[-1] > broken[int(0.8 * len(broken))], "no new cracks while the platen loads"
    cracks = list(csv.DictReader(open(os.path.join(out, "cracks.csv"))))
    assert len(cracks) == s["bonds"]["broken"]
    print("bonds created", s["bonds"]["created"], "broken", s["bonds"]["broken"])
print("example ok:", s["name"], s["steps"], "steps")
PY

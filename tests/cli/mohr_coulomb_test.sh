#!/usr/bin/env bash
# micpdem mohr-coulomb on three synthetic triaxial result folders made from c = 50 kPa,
# phi = 35 deg (sigma_1 from the closed form): the fit recovers them to 1e-9; a folder without
# summary.json or without a triaxial section gives one line naming it and exit code 2.
set -u
micpdem="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
python3 - "$work" <<'PY'
import json, math, os, sys
c, phi = 50e3, math.radians(35)
s = math.sin(phi)
for p3 in (50e3, 100e3, 200e3):
    s1 = p3 * (1 + s) / (1 - s) + 2 * c * math.cos(phi) / (1 - s)
    d = os.path.join(sys.argv[1], f"tx{int(p3 / 1e3)}")
    os.makedirs(d)
    json.dump({"triaxial": {"confining_pressure": p3, "peak_deviator": s1 - p3,
                            "axial_strain_at_peak": 0.05, "peak_found": p3 < 150e3}},
              open(os.path.join(d, "summary.json"), "w"))
os.makedirs(os.path.join(sys.argv[1], "empty"))
os.makedirs(os.path.join(sys.argv[1], "heap"))
json.dump({"heap": {"theta_deg": 20}}, open(os.path.join(sys.argv[1], "heap", "summary.json"), "w"))
PY
cd "$work"
"$micpdem" mohr-coulomb tx50 tx100 tx200 --out fit/mc.json >out 2>err || fail "exit $?: $(cat err)"
grep -q "found" out && grep -q "none: deviator at the end strain" out || fail "table: $(cat out)"
grep -q "no peak" err || fail "no warning about the test without a peak: $(cat err)"
python3 - <<'PY' || fail "fit: $(cat fit/mc.json)"
import json
r = json.load(open("fit/mc.json"))
assert abs(r["friction_angle_deg"] - 35) < 1e-9, r["friction_angle_deg"]
assert abs(r["cohesion"] - 50e3) < 1e-9 * 50e3, r["cohesion"]
assert abs(r["r_squared"] - 1) < 1e-12 and len(r["tests"]) == 3 and not r["all_peaks_found"]
PY
[ -f fit/mc.gp ] || fail "no Mohr-circle script"
if command -v gnuplot >/dev/null; then
  [ "$(head -c 8 fit/mc.png | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "mc.png is not a PNG"
fi
for bad in "empty:no summary.json" "heap:no key 'triaxial'"; do
  folder=${bad%%:*}
  "$micpdem" mohr-coulomb tx50 "$folder" --out x.json >/dev/null 2>err
  code=$?
  [ "$code" -eq 2 ] || fail "$folder: exit code $code (expected 2)"
  [ "$(wc -l <err)" -eq 1 ] || fail "$folder: expected one line: $(cat err)"
  grep -q "$folder" err && grep -qF "${bad#*:}" err || fail "$folder: $(cat err)"
  [ ! -e x.json ] || fail "$folder: wrote x.json"
done
"$micpdem" mohr-coulomb tx50 --out x.json >/dev/null 2>err && fail "one test accepted"
echo "mohr_coulomb_test: ok"

#!/usr/bin/env bash
# The high-cementation UCS example (issue acceptance): examples/08_damage/ucs_graded9.toml with the
# unit cell's bonds fails (a peak, then the stress falls to 10 % of it), writes the image
# sequences on both branches and gives a failure classification other than "none".
# Usage: damage_example_test.sh MICPDEM EXAMPLE
set -u
micpdem="$1"
example="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$micpdem" run "$example" --out "$out" --quiet >"$out/stdout" 2>"$out/stderr" || {
  echo "FAIL: $example exited non-zero"; cat "$out/stderr"; exit 1; }
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
c, d = s["compression"], s["damage"]
assert s["status"] == "completed", s["status"]
assert c["peak_found"], c
assert d["classification"] != "none", d["classification"]
levels = {l["tag"]: l for l in d["levels"]}
for tag in ["before_010", "before_020", "before_050", "before_075", "before_100",
            "after_075", "after_050", "after_020", "after_010"]:
    assert levels[tag]["reached"], tag
    for view in ["unrolled", "face"]:
        for q in ["horizontal_strain", "distance_change"]:
            png = os.path.join(out, f"damage_map_{view}_{q}_{tag}.png")
            if d["images_written"]:
                assert open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", png
            assert os.path.exists(png[:-4] + ".csv"), png
assert s["bonds"]["broken"] > 0.1 * s["bonds"]["created"], s["bonds"]
print("peak %.4g Pa at %.4g, %d of %d bonds broken, classification %s" % (
    c["peak_stress"], c["strain_at_peak"], s["bonds"]["broken"], s["bonds"]["created"],
    d["classification"]))
PY

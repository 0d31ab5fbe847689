#!/usr/bin/env bash
# A sweep over the seed as well as a parameter: sweep_seeds.csv holds one row per ensemble (the
# cases that differ only in their seed) with the mean and sample standard deviation of every
# headline, equal to those computed from sweep.csv.
# Usage: sweep_seeds_test.sh MICPDEM SOURCE_DIR
set -euo pipefail
micpdem=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$2/tests/cli/ucs_small.toml" "$work/s.toml"
printf '\n[output]\nparticles_vtk = false\ncontacts_vtk = false\nplots = false\n' >>"$work/s.toml"
printf '\n[sweep]\n"bonds.normal_cohesion" = [1e5, 2e5]\n"simulation.seed" = [1, 2, 3]\n' >>"$work/s.toml"
"$micpdem" sweep "$work/s.toml" --out "$work/out" --jobs 2 --max-steps 15000 >"$work/log" 2>&1 || { cat "$work/log"; exit 1; }
python3 - "$work/out" <<'PY'
import csv, json, os, statistics, sys
out = sys.argv[1]
cases = list(csv.DictReader(open(os.path.join(out, "sweep.csv"))))
ensembles = list(csv.DictReader(open(os.path.join(out, "sweep_seeds.csv"))))
assert len(cases) == 6 and len(ensembles) == 2, (len(cases), len(ensembles))
name = "compression.initial_stiffness"
spread = False
for e in ensembles:
    assert e["seeds_completed"] == "3"
    x = [float(c[name]) for c in cases if c["bonds.normal_cohesion"] == e["bonds.normal_cohesion"]]
    assert len(x) == 3
    mean, sd = float(e[name + "_mean"]), float(e[name + "_sd"])
    assert abs(mean - statistics.mean(x)) <= 1e-9 * abs(mean), (mean, x)
    assert abs(sd - statistics.stdev(x)) <= 1e-9 * max(sd, 1e-300), (sd, x)
    spread = spread or sd > 0
    print(f"cohesion {e['bonds.normal_cohesion']}: {name} mean {mean:.4g}, sd {sd:.3g} over {x}")
assert spread, "the seeds gave identical results"
stats = json.load(open(os.path.join(out, "sweep.json")))["seed_statistics"]
assert len(stats) == 2 and stats[0]["seeds_completed"] == 3
# The plots over the seeds: sweep_seeds.gp reads the mean and sd columns of the plotted headline,
# seed_band_compression.csv holds one band per ensemble.
import re
gp = open(os.path.join(out, "sweep_seeds.gp")).read()
header = open(os.path.join(out, "sweep_seeds.csv")).readline().strip().split(",")
for var, name in (("c_mean", "compression.peak_stress_mean"), ("c_sd", "compression.peak_stress_sd")):
    column = int(re.search(rf"^{var} = (\d+)", gp, re.M).group(1))
    assert header[column - 1] == name, (var, column, header[column - 1])
band = open(os.path.join(out, "seed_band_compression.csv")).read()
assert band.count("# ensemble ") == 2, band[:300]
print("sweep_seeds_test: ok")
PY

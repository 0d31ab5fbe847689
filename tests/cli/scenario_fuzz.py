#!/usr/bin/env python3
"""Seeded mutation fuzz of the scenario loader (docs/reliability.md).

A few hundred mutants of small scenarios (values swapped for extremes and wrong types, lines
dropped, duplicated or cut, names with commas and newlines, stray bytes) go through
`micpdem check`, a handful through `micpdem run --max-steps 5`. A mutant fails the test when the
program crashes (a signal), hangs (timeout), exits with a code other than 0 or 2 (run: 0, 1 with
summary.json "failed", or 2), writes a file in check or after exit code 2, or gives an exit 2
whose error is not one line.

Usage: scenario_fuzz.py MICPDEM SOURCE_DIR [--seed N] [--mutants N] [--runs N]
"""
import argparse
import json
import os
import random
import subprocess
import sys
import tempfile

OK = """[simulation]
gravity = [0, 0, -9.81]
local_damping = 0.2
[stop]
max_time = 0.01
[output]
history_interval = 50
particles_vtk = false
contacts_vtk = false
plots = false
[[material]]
name = "sand"
density = 2650.0
contact_modulus = 1e7
friction_angle_deg = 30
[[particles]]
type = "lattice"
material = "sand"
lower = [0, 0, 0.002]
upper = [0.008, 0.008, 0.006]
spacing = 0.0025
radius = 0.001
jitter = 0.0001
[[wall]]
name = "floor"
type = "plane"
point = [0, 0, 0]
material = "sand"
"""

FILE = """[simulation]
time_step = 1e-6
[stop]
max_steps = 100
[output]
particles_vtk = true
contacts_vtk = false
plots = false
snapshot_interval = 2
[[material]]
name = "glass"
density = 2500
contact_modulus = 5e6
[[particles]]
type = "file"
file = "spheres.txt"
material = "glass"
velocity = [0, 0, -0.1]
[[particles]]
type = "sphere"
center = [0, 0, 0.01]
radius = 0.002
fixed = true
material = "glass"
[[wall]]
name = "floor"
type = "plate"
center = [0, 0, 0]
half_size = [0.01, 0.01, 0]
material = "glass"
[bonds]
parameters = "explicit"
normal_cohesion = 1e5
shear_cohesion = 1e5
contact_modulus = 1e7
stiffness_ratio = 0.3
friction_angle_deg = 30
"""

SPHERES = "0 0 0.002 0.001\n0.0021 0 0.002 0.001\n0 0.0021 0.002 0.001 1\n0 0.0031 0.002 0.001 1\n"

EXTREMES = ["0", "-1", "1e308", "-1e308", "1e-300", "nan", "inf", "-inf", "9223372036854775807",
            "-9223372036854775808", "1.5", "3", "true", '"x"', '""', "[]", "[1, 2]",
            "[1e308, 1e308, 1e308]", "[nan, 0, 0]", "{}", "1e30", "0.5", "100000000"]
NAMES = ['"a,b"', '"a\\nb"', '"../up"', '"/abs"', '"x" ', '"' + "n" * 200 + '"', '"sp ace"',
         '"floor"', '"sand"', '"platen"', '"mould"', '"é"', '"a\\u0000b"']
BYTES = [",", "\n", '"', "[", "]", "=", "\\", "#", "\x00", "\x7f", "{", ".", "-", "'"]


def mutate(text, rng):
    lines = text.split("\n")
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        kind = rng.randrange(9)
        i = rng.randrange(len(lines))
        line = lines[i]
        if kind <= 2 and "=" in line:  # a value swapped for an extreme or a name
            key = line.split("=", 1)[0]
            value = rng.choice(NAMES if '"' in line and rng.random() < 0.6 else EXTREMES)
            lines[i] = key + "= " + value
        elif kind == 3:
            del lines[i]
        elif kind == 4:
            lines.insert(i, line)
        elif kind == 5 and line:
            j = rng.randrange(len(line) + 1)
            lines[i] = line[:j] + rng.choice(BYTES) + line[j:]
        elif kind == 6 and "=" in line:  # a misspelt key
            key, value = line.split("=", 1)
            key = key.strip()
            if key:
                j = rng.randrange(len(key))
                lines[i] = key[:j] + key[j + 1:] + " =" + value
        elif kind == 7:  # a table header added or repeated
            lines.insert(i, rng.choice(["[stop]", "[[wall]]", "[[material]]", "[compression]",
                                        "[heap]", "[bonds]", "[sample]", "[sweep]", "[damage]"]))
        elif kind == 8:
            text = "\n".join(lines)
            return text[: rng.randrange(len(text) + 1)]
    return "\n".join(lines)


def files_below(folder):
    return sorted(os.path.relpath(os.path.join(r, f), folder)
                  for r, _, fs in os.walk(folder) for f in fs)


def error_lines(stderr):
    return [l for l in stderr.splitlines() if not l.startswith("warning: ")]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("micpdem")
    parser.add_argument("source_dir")
    parser.add_argument("--seed", type=int, default=int(os.environ.get("MICPDEM_FUZZ_SEED", 28)))
    parser.add_argument("--mutants", type=int, default=200)
    parser.add_argument("--runs", type=int, default=8)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    cli = os.path.join(args.source_dir, "tests", "cli")
    seeds = {"ok": OK, "file": FILE}
    for name in ("ucs_small.toml", "triaxial_small.toml", "slump_small.toml"):
        with open(os.path.join(cli, name)) as f:
            seeds[name] = f.read()
    failures = []

    def fail(what, mutant, proc):
        failures.append(f"{what}\n--- mutant ---\n{mutant}\n--- stderr ---\n{proc.stderr if proc else ''}")

    with tempfile.TemporaryDirectory(prefix="micpdem-fuzz-") as work:
        for n in range(args.mutants + args.runs):
            running = n >= args.mutants
            seed_name = rng.choice(["ok", "file"] if running else sorted(seeds))
            mutant = mutate(seeds[seed_name], rng)
            case = os.path.join(work, f"m{n:04d}")
            os.makedirs(case)
            with open(os.path.join(case, "spheres.txt"), "w") as f:
                f.write(SPHERES)
            path = os.path.join(case, "scenario.toml")
            with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
                f.write(mutant)
            before = files_below(case)
            cwd = os.path.join(case, "cwd")
            os.makedirs(cwd)
            out = os.path.join(case, "out")
            command = ([args.micpdem, "run", path, "--out", out, "--max-steps", "5", "--quiet"]
                       if running else [args.micpdem, "check", path])
            try:
                proc = subprocess.run(command, cwd=cwd, capture_output=True, text=True,
                                      errors="replace", timeout=60 if running else 20)
            except subprocess.TimeoutExpired:
                fail(f"mutant {n} ({seed_name}): hang: {' '.join(command[1:2])} timed out", mutant, None)
                continue
            code = proc.returncode
            label = f"mutant {n} ({seed_name}, {command[1]})"
            if code < 0:
                fail(f"{label}: killed by signal {-code}", mutant, proc)
                continue
            allowed = (0, 1, 2) if running else (0, 2)
            if code not in allowed:
                fail(f"{label}: exit code {code}", mutant, proc)
                continue
            if "AddressSanitizer" in proc.stderr or "runtime error:" in proc.stderr:
                fail(f"{label}: sanitizer report", mutant, proc)
                continue
            extra = sorted(set(files_below(case)) - set(before))
            if extra and (not running or code == 2):
                fail(f"{label}: exit {code} wrote {extra}", mutant, proc)
                continue
            if code == 2 and os.path.exists(out):
                fail(f"{label}: exit 2 made the --out folder", mutant, proc)
                continue
            if code == 2:
                errors = error_lines(proc.stderr)
                if len(errors) != 1 or not errors[0].startswith("error: "):
                    fail(f"{label}: exit 2 without a one-line error", mutant, proc)
                    continue
            if running and code == 1:
                try:
                    with open(os.path.join(out, "summary.json")) as f:
                        status = json.load(f)["status"]
                except (OSError, ValueError, KeyError) as e:
                    fail(f"{label}: exit 1 without a summary.json ({e})", mutant, proc)
                    continue
                if status != "failed":
                    fail(f"{label}: exit 1 with status {status!r}", mutant, proc)
    if failures:
        print(f"scenario_fuzz: {len(failures)} failing mutants (seed {args.seed}):")
        for f in failures[:5]:
            print(f)
        sys.exit(1)
    print(f"scenario_fuzz: ok ({args.mutants} checked, {args.runs} run; seed {args.seed})")


if __name__ == "__main__":
    main()

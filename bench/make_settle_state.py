#!/usr/bin/env python3
"""Initial state of the settle benchmark (docs/performance.md), the project's own generator.

20 000 spheres of radius 1 mm and density 2500 kg/m^3 on a 25 x 25 x 32 lattice of spacing
2.4 mm, centred in a 60 x 60 mm box with its floor at z = 0, each site moved by a seeded uniform
jitter of at most 0.15 mm per axis: no two spheres and no sphere and wall overlap (the smallest
gaps are 0.1 mm between spheres, 0.05 mm to a wall). Writes, into OUTDIR (default .):
  settle_init.txt   x y z r per line, metres, after one '#' comment line (micpdem, YADE)
  settle_init.data  the same spheres as a LIGGGHTS data file (atom_style granular)
The same seed gives the same file on every machine (CPython's Mersenne Twister), so every code
that reads these files starts from the same particles.
Usage: bench/make_settle_state.py [OUTDIR] [--seed S]
"""
import pathlib
import random
import sys

NX, NY, NZ = 25, 25, 32
SPACING = 2.4e-3
RADIUS = 1.0e-3
DENSITY = 2500.0
BOX = 0.06
JITTER = 0.15e-3


def spheres(seed):
    rng = random.Random(seed)
    origin = 0.5 * (BOX - (NX - 1) * SPACING)  # 1.2 mm: the lattice centred in the box
    out = []
    for k in range(NZ):
        for j in range(NY):
            for i in range(NX):
                x = origin + i * SPACING + rng.uniform(-JITTER, JITTER)
                y = origin + j * SPACING + rng.uniform(-JITTER, JITTER)
                z = origin + k * SPACING + rng.uniform(-JITTER, JITTER)
                out.append((x, y, z))
    return out


def main(argv):
    seed = 2026
    args = list(argv)
    if "--seed" in args:
        at = args.index("--seed")
        seed = int(args[at + 1])
        del args[at:at + 2]
    outdir = pathlib.Path(args[0] if args else ".")
    outdir.mkdir(parents=True, exist_ok=True)
    centres = spheres(seed)
    lines = [f"# settle benchmark: {len(centres)} spheres r = {RADIUS} m, jittered lattice, seed {seed}"]
    lines += [f"{x:.17g} {y:.17g} {z:.17g} {RADIUS:.17g}" for x, y, z in centres]
    (outdir / "settle_init.txt").write_text("\n".join(lines) + "\n")
    top = max(z for _, _, z in centres) + 2 * RADIUS
    data = [
        f"LIGGGHTS data file: settle benchmark, seed {seed}",
        "",
        f"{len(centres)} atoms",
        "1 atom types",
        "",
        f"0 {BOX} xlo xhi",
        f"0 {BOX} ylo yhi",
        f"0 {top:.6g} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    data += [f"{n + 1} 1 {2 * RADIUS:.17g} {DENSITY} {x:.17g} {y:.17g} {z:.17g}"
             for n, (x, y, z) in enumerate(centres)]
    (outdir / "settle_init.data").write_text("\n".join(data) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""Heap angle against the grains' friction angle, from Python (docs/python.md).

Each case is the heap test of examples/09_sweep/heap_friction_sweep.toml (1 000 grains poured into a
30 mm mould that is then removed) with the friction angle changed in a dict, run with
micpdem.run() (the full `micpdem run` procedure, lab test included). Writes heap_angle.csv and,
when matplotlib is installed, heap_angle.png (otherwise it says so and writes the CSV only).

    PYTHONPATH=build/python python3 examples/12_python/friction_sweep.py --out results/py-sweep
    ... --tiny   (or MICPDEM_EXAMPLE_TINY=1): 300 grains, two angles, a smoke test (~1 min)
"""
import argparse
import copy
import csv
import os
import pathlib
import tomllib

import micpdem

HERE = pathlib.Path(__file__).resolve().parent
BASE = HERE.parent / "09_sweep" / "heap_friction_sweep.toml"


def heap_angle(base: dict, friction_deg: float, out: pathlib.Path, threads: int) -> dict:
    scenario = copy.deepcopy(base)
    scenario["material"][0]["friction_angle_deg"] = friction_deg
    result = micpdem.run(scenario, out=out, threads=threads, base_dir=out.parent,
                         overwrite=True)  # a rerun of the example replaces its results
    heap = result.summary["heap"]
    return {"friction_angle_deg": friction_deg, "theta_deg": heap.get("theta_deg", float("nan")),
            "converged": heap["converged"], "grains": result.summary["particles"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results/python-friction-sweep")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--tiny", action="store_true", default=bool(os.environ.get("MICPDEM_EXAMPLE_TINY")))
    args = parser.parse_args()

    base = tomllib.loads(BASE.read_text())
    base.pop("sweep")
    base["output"]["plots"] = False  # the plot is drawn here
    angles = [15.0, 20.0, 25.0, 30.0, 35.0]
    if args.tiny:
        base["sample"]["grains"] = 300
        base["sample"]["porosity"] = 0.45  # 300 larger grains jam before 0.40 in this mould
        base["heap"]["settle_unbalanced_force"] = 0.2
        base["heap"]["rest_unbalanced_force"] = 0.2
        angles = [15.0, 35.0]
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    rows = []
    for phi in angles:
        row = heap_angle(base, phi, out / f"phi_{phi:g}", args.threads)
        rows.append(row)
        print(f"friction {phi:5.1f} deg: heap angle {row['theta_deg']:.2f} deg"
              f" ({'converged' if row['converged'] else 'not converged'})")
    with open(out / "heap_angle.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"matplotlib not installed: wrote {out / 'heap_angle.csv'} only")
        return
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([r["friction_angle_deg"] for r in rows], [r["theta_deg"] for r in rows], "o-")
    ax.set_xlabel("grain friction angle [deg]")
    ax.set_ylabel("heap angle theta [deg]")
    ax.set_title(f"heap test, {rows[0]['grains']} grains")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "heap_angle.png", dpi=120)
    print(f"wrote {out / 'heap_angle.csv'} and {out / 'heap_angle.png'}")


if __name__ == "__main__":
    main()

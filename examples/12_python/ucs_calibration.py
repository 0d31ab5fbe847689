#!/usr/bin/env python3
"""Calibrates the bond cohesion of a small bonded column on its UCS peak with scipy.optimize.

The unknown is the bonds' cohesion C (normal = shear, Pa); each evaluation runs the unconfined
compression test of a jittered lattice column with micpdem.run() (bonds, platen, peak detection:
the `micpdem run` procedure) and reads summary["compression"]["peak_stress"]. scipy's secant
root finder drives log10(C) until the peak matches the target within --rtol. Writes
calibration.csv (every evaluation) and prints the calibrated C.

    PYTHONPATH=build/python python3 examples/12_python/ucs_calibration.py --target 2.0e5
    ... --tiny   (or MICPDEM_EXAMPLE_TINY=1): a shorter column, at most 3 evaluations (~1 min)
"""
import argparse
import csv
import math
import os
import pathlib

import scipy.optimize

import micpdem


def column(cohesion: float, tiny: bool) -> dict:
    """A bonded lattice column between a floor and a platen (SI units)."""
    height = 0.015 if tiny else 0.023
    return {
        "simulation": {"name": "ucs-calibration", "seed": 1, "gravity": [0, 0, -9.81],
                       "local_damping": 0.4},
        "output": {"history_interval": 1000, "particles_vtk": False, "contacts_vtk": False,
                   "plots": False},
        "material": [{"name": "grain", "density": 2650.0, "contact_modulus": 5e7,
                      "stiffness_ratio": 0.3, "friction_angle_deg": 30.0}],
        "particles": [{"type": "lattice", "material": "grain", "lower": [-0.004, -0.004, 0.001],
                       "upper": [0.004, 0.004, height], "spacing": 0.0021, "jitter": 0.00005,
                       "radius": 0.001}],
        "bonds": {"parameters": "explicit", "normal_cohesion": cohesion,
                  "shear_cohesion": cohesion, "contact_modulus": 5e7, "stiffness_ratio": 0.3,
                  "friction_angle_deg": 30.0, "interaction_distance_factor": 1.1},
        "wall": [{"name": "floor", "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1],
                  "material": "grain"},
                 {"name": "platen", "type": "plane", "point": [0, 0, height + 0.007],
                  "normal": [0, 0, -1], "material": "grain"}],
        "compression": {"top": "platen", "bottom": "floor", "remove_at_start": [],
                        "start_time": 0.01, "strain_rate": 0.04 if tiny else 0.02,
                        "max_axial_strain": 0.05, "stop_after_drop": 0.3,
                        "record_interval": 250},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", type=float, default=None,
                        help="UCS peak to match, Pa (default: 1.6 x the peak at C = 1e5 Pa)")
    parser.add_argument("--rtol", type=float, default=0.02)
    parser.add_argument("--out", default="results/python-ucs-calibration")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--tiny", action="store_true", default=bool(os.environ.get("MICPDEM_EXAMPLE_TINY")))
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    evaluations = []

    def peak(log_c: float) -> float:
        c = 10.0 ** log_c
        result = micpdem.run(column(c, args.tiny), out=out / f"eval_{len(evaluations)}",
                             threads=args.threads, base_dir=out, overwrite=True)
        p = result.summary["compression"]["peak_stress"]
        evaluations.append({"cohesion_pa": c, "peak_stress_pa": p,
                            "peak_found": result.summary["compression"]["peak_found"]})
        print(f"  C = {c:10.4g} Pa -> UCS peak {p:10.4g} Pa")
        return p

    first = peak(5.0)
    target = args.target if args.target is not None else 1.6 * first
    print(f"target UCS peak {target:.4g} Pa")
    # Secant on log10(C) of log(peak / target): the peak is close to proportional to C.
    solution = scipy.optimize.root_scalar(
        lambda x: math.log(peak(x) / target) if x != 5.0 else math.log(first / target),
        x0=5.0, x1=5.0 + math.log10(target / first), method="secant",
        xtol=math.log10(1 + args.rtol), maxiter=2 if args.tiny else 8)
    best = min(evaluations, key=lambda e: abs(math.log(e["peak_stress_pa"] / target)))
    with open(out / "calibration.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(evaluations[0]))
        writer.writeheader()
        writer.writerows(evaluations)
    print(f"calibrated C = {best['cohesion_pa']:.4g} Pa: peak {best['peak_stress_pa']:.4g} Pa "
          f"(target {target:.4g} Pa, {len(evaluations)} runs, secant "
          f"{'converged' if solution.converged else 'stopped at maxiter'}); "
          f"wrote {out / 'calibration.csv'}")


if __name__ == "__main__":
    main()

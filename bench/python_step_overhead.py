#!/usr/bin/env python3
"""Cost of stepping from Python against the CLI on the settle benchmark (bench/settle.toml).

For each repeat, interleaved so that both see the same machine state:
  cli     `micpdem run settle.toml --max-steps N`: its summary's stepping_seconds (the run loop,
          output excluded; set-up excluded)
  py      micpdem.Simulation(settle.toml).step(N): one call (set-up excluded)
  py_loop N calls of sim.step() (one step each), with --per-step-calls
Prints the medians and py/cli ratios, checks that the state hashes agree, and writes
build/bench/python_step_overhead.md.

    PYTHONPATH=build/python python3 bench/python_step_overhead.py [--steps 20000] [--repeats 3]
        [--threads 1] [--per-step-calls]
Environment: MICPDEM_SHARED (optional), a folder whose bench/gen_settle.py makes the state instead
of the project's bench/make_settle_state.py.
"""
import argparse
import json
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

import micpdem

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--per-step-calls", action="store_true")
    args = parser.parse_args()

    shared = os.environ.get("MICPDEM_SHARED")
    gen = (pathlib.Path(shared) / "bench" / "gen_settle.py" if shared
           else ROOT / "bench" / "make_settle_state.py")
    if not gen.is_file():
        sys.exit(f"cannot find {gen}")
    bench = ROOT / "build" / "bench"
    bench.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, str(gen), str(bench)], check=True, capture_output=True)
    scenario = bench / "settle.toml"
    shutil.copy(ROOT / "bench" / "settle.toml", scenario)

    times = {"cli": [], "py": [], "py_loop": []}
    hashes = set()
    for rep in range(args.repeats):
        out = bench / f"py_overhead_cli_{rep}"
        subprocess.run([micpdem.executable(), "run", str(scenario), "--out", str(out), "--threads",
                        str(args.threads), "--max-steps", str(args.steps), "--quiet", "--overwrite"],
                       check=True, capture_output=True)
        summary = json.loads((out / "summary.json").read_text())
        times["cli"].append(summary["stepping_seconds"])
        hashes.add(summary["state_hash"])

        sim = micpdem.Simulation(scenario, threads=args.threads)
        t0 = time.perf_counter()
        sim.step(args.steps)
        times["py"].append(time.perf_counter() - t0)
        hashes.add(sim.state_hash())
        del sim

        if args.per_step_calls:
            sim = micpdem.Simulation(scenario, threads=args.threads)
            step = sim.step
            t0 = time.perf_counter()
            for _ in range(args.steps):
                step()
            times["py_loop"].append(time.perf_counter() - t0)
            hashes.add(sim.state_hash())
            del sim
        print(f"repeat {rep}: " + ", ".join(f"{k} {v[-1]:.3f} s" for k, v in times.items() if v),
              flush=True)

    cli = statistics.median(times["cli"])
    lines = [f"settle benchmark, {args.steps} steps, {args.threads} thread(s), "
             f"median of {args.repeats}; load average {os.getloadavg()[0]:.1f} "
             f"on {os.cpu_count()} CPUs at the end",
             f"cli stepping_seconds: {cli:.3f} s  ({', '.join(f'{t:.3f}' for t in times['cli'])})"]
    for key in ("py", "py_loop"):
        if times[key]:
            med = statistics.median(times[key])
            lines.append(f"{key}: {med:.3f} s ({', '.join(f'{t:.3f}' for t in times[key])}); "
                         f"ratio to cli {med / cli:.4f} ({100 * (med / cli - 1):+.2f} %)")
    lines.append("state hashes " + ("agree" if len(hashes) == 1 else f"DIFFER: {sorted(hashes)}"))
    text = "\n".join(lines)
    print(text)
    (bench / "python_step_overhead.md").write_text(text + "\n")
    if len(hashes) != 1:
        sys.exit(1)


if __name__ == "__main__":
    main()

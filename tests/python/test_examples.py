"""The Python examples (examples/12_python/) run shortened (--tiny) and write what they say."""
import csv
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def run_example(name, out, *extra):
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, str(SOURCE_DIR / "examples/12_python" / name), "--tiny",
                           "--out", str(out), *extra], capture_output=True, text=True, env=env,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


def test_friction_sweep_tiny(tmp_path):
    stdout = run_example("friction_sweep.py", tmp_path)
    with open(tmp_path / "heap_angle.csv") as f:
        rows = list(csv.DictReader(f))
    assert [float(r["friction_angle_deg"]) for r in rows] == [15.0, 35.0]
    theta = [float(r["theta_deg"]) for r in rows]
    assert all(0 < t < 90 for t in theta), stdout
    assert theta[1] > theta[0], stdout  # more friction, a steeper heap
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib not installed" in stdout
    else:
        assert (tmp_path / "heap_angle.png").stat().st_size > 1000


def test_ucs_calibration_tiny(tmp_path):
    pytest.importorskip("scipy")
    stdout = run_example("ucs_calibration.py", tmp_path)
    with open(tmp_path / "calibration.csv") as f:
        rows = list(csv.DictReader(f))
    assert 2 <= len(rows) <= 4, stdout
    peaks = [float(r["peak_stress_pa"]) for r in rows]
    assert all(p > 0 for p in peaks), stdout
    target = 1.6 * peaks[0]
    best = min(peaks, key=lambda p: abs(p / target - 1))
    assert abs(best / target - 1) < 0.15, stdout  # the optimiser got close to the target
    assert "calibrated C" in stdout

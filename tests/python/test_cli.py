"""Python vs the micpdem program: the same state hash for the same scenario and threads, and
micpdem.run() (the CLI's full procedure in a child process) returning the result folder."""
import json
import subprocess

import numpy as np
import pytest

import micpdem


def cli_hash(tmp_path, scenario, steps, threads):
    path = tmp_path / "case.toml"
    path.write_text(micpdem.scenario_toml(scenario))
    out = tmp_path / f"out_{steps}_{threads}"
    subprocess.run([micpdem.executable(), "run", str(path), "--out", str(out), "--threads",
                    str(threads), "--max-steps", str(steps), "--quiet"], check=True,
                   capture_output=True)
    return json.loads((out / "summary.json").read_text())


@pytest.mark.parametrize("threads", [1, 2])
def test_state_hash_equals_the_cli(tmp_path, pour, threads):
    summary = cli_hash(tmp_path, pour, 300, threads)
    sim = micpdem.Simulation(pour, threads=threads)
    sim.step(300)
    assert summary["steps"] == 300
    assert sim.state_hash() == summary["state_hash"]
    assert sim.summary["neighbor_list_builds"] == summary["neighbor_list_builds"]


def test_state_hash_equals_the_cli_with_bonds_made_during_the_run(tmp_path, bonded_pour):
    bonded_pour["bonds"]["time_step"] = 2e-6  # the step changes when the bonds are made
    summary = cli_hash(tmp_path, bonded_pour, 600, 1)
    sim = micpdem.Simulation(bonded_pour)
    sim.step(300)
    sim.step(300)  # in two calls: the same as one
    assert sim.bonded and summary["bonds"]["created"] == sim.bonds().size > 0
    assert sim.time_step == pytest.approx(2e-6)
    assert sim.state_hash() == summary["state_hash"]


def test_run_returns_the_result_folder(tmp_path, pour):
    result = micpdem.run(pour, out=tmp_path / "res", max_steps=200, base_dir=tmp_path)
    assert result.summary["status"] == "completed" and result.summary["steps"] == 200
    assert (tmp_path / "res" / "scenario.toml").is_file()
    assert not list(tmp_path.glob(".micpdem-*.toml"))  # the temporary scenario is gone
    h = result.history
    assert "time" in h and "kinetic_energy" in h
    time = np.asarray(h["time"])
    assert time[0] == 0 and time[-1] == pytest.approx(result.summary["simulated_time"])
    assert np.all(np.diff(time) > 0)
    units = h.units if hasattr(h, "units") else h.attrs["units"]
    assert units["time"] == "s"
    sim = micpdem.Simulation(pour)
    sim.step(200)
    assert result.state_hash == sim.state_hash()
    again = micpdem.read_results(tmp_path / "res")
    assert again.summary == result.summary and "history" in again.tables


def test_run_bad_scenario_raises_the_one_line_error(tmp_path, pour):
    pour["stop"]["max_steps"] = -3
    with pytest.raises(micpdem.ScenarioError, match="max_steps") as e:
        micpdem.run(pour, out=tmp_path / "res", base_dir=tmp_path)
    assert "\n" not in str(e.value) and str(e.value).startswith("<dict>: ")
    with pytest.raises(micpdem.ScenarioError, match="threads"):
        micpdem.run(pour, threads=0)


def test_run_into_a_result_folder_needs_overwrite(tmp_path, pour):
    micpdem.run(pour, out=tmp_path / "res", max_steps=20, base_dir=tmp_path)
    with pytest.raises(micpdem.ScenarioError, match="holds the results of another run"):
        micpdem.run(pour, out=tmp_path / "res", max_steps=20, base_dir=tmp_path)
    result = micpdem.run(pour, out=tmp_path / "res", max_steps=30, base_dir=tmp_path,
                         overwrite=True)
    assert result.summary["steps"] == 30


def test_run_resumes_from_its_checkpoint_bit_for_bit(tmp_path, pour):
    pour.setdefault("output", {})["checkpoint_interval"] = 100
    whole = micpdem.run(pour, out=tmp_path / "whole", max_steps=300, base_dir=tmp_path)
    # Stopped at 250: its last checkpoint is at step 200; resumed to 300.
    micpdem.run(pour, out=tmp_path / "cut", max_steps=250, base_dir=tmp_path)
    resumed = micpdem.run(pour, out=tmp_path / "cut", max_steps=300, base_dir=tmp_path,
                          resume=True)
    assert resumed.summary["resumes"] == 1
    assert resumed.state_hash == whole.state_hash
    with pytest.raises(micpdem.ScenarioError, match="resume"):
        micpdem.run(pour, resume=True)

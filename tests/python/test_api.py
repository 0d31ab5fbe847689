"""micpdem Python API: loading, errors, stepping, array shapes/units, zero-copy views, writes."""
import gc
import math
import threading
import tomllib

import numpy as np
import pytest

import micpdem
from conftest import SOURCE_DIR


def test_import_and_version():
    assert isinstance(micpdem.__version__, str) and micpdem.__version__
    assert issubclass(micpdem.ScenarioError, ValueError)


def test_load_scenario_file():
    sc = micpdem.load_scenario(SOURCE_DIR / "examples/01_pour/pour.toml")
    assert sc.name == "pour"
    assert sc.materials == ["glass"]
    assert sc.max_time == pytest.approx(0.6)
    assert sc.lab_tests == []


def test_dict_and_file_give_the_same_simulation(tmp_path):
    path = SOURCE_DIR / "examples/01_pour/pour.toml"
    table = tomllib.loads(path.read_text())
    from_dict = micpdem.Simulation(micpdem.load_scenario(table, base_dir=path.parent))
    from_file = micpdem.Simulation(path)
    assert len(from_dict) == len(from_file) == 2250
    from_dict.step(30)
    from_file.step(30)
    assert from_dict.state_hash() == from_file.state_hash()


def test_errors_are_one_line_and_the_file_loaders(tmp_path, pour):
    pour["simulation"]["local_damping"] = 1.5
    with pytest.raises(micpdem.ScenarioError) as from_dict:
        micpdem.load_scenario(pour)
    message = str(from_dict.value)
    assert "\n" not in message
    assert message.startswith("<dict>: ") and "local_damping" in message and "1.5" in message
    # The same scenario as a file: the same message but for the name.
    path = tmp_path / "bad.toml"
    path.write_text(micpdem.scenario_toml(pour))
    with pytest.raises(micpdem.ScenarioError) as from_file:
        micpdem.load_scenario(path)
    assert str(from_file.value) == message.replace("<dict>", str(path), 1)


@pytest.mark.parametrize("change, words", [
    (lambda s: s.update(bogus={"a": 1}), "unknown top-level key 'bogus'"),
    (lambda s: s["material"][0].update(density=None), "None"),
    (lambda s: s["material"][0].update(density="heavy"), "density"),
    (lambda s: s.pop("material"), "material"),
])
def test_bad_dicts(pour, change, words):
    change(pour)
    with pytest.raises(micpdem.ScenarioError, match=words) as e:
        micpdem.load_scenario(pour)
    assert "\n" not in str(e.value)


def test_missing_file_and_bad_threads(tmp_path, pour):
    with pytest.raises(micpdem.ScenarioError, match="not found"):
        micpdem.load_scenario(tmp_path / "nothing.toml")
    with pytest.raises(micpdem.ScenarioError, match="threads"):
        micpdem.Simulation(pour, threads=0)
    with pytest.raises(TypeError):
        micpdem.load_scenario(42)


def test_step_and_units_in_free_fall(pour):
    del pour["wall"]  # no walls: the lattice falls freely
    pour["simulation"]["local_damping"] = 0.0
    sim = micpdem.Simulation(pour)
    dt = sim.time_step
    assert 0 < dt < 1e-3
    z0 = sim.by_id(sim.positions)[:, 2].copy()
    sim.step(200)
    assert sim.step_count == 200
    assert sim.time == pytest.approx(200 * dt, rel=1e-12)
    # Velocities are the leapfrog's half-step values (m/s): the initial velocity counts as
    # v(-dt/2), so after n steps of free fall v = -g n dt exactly; positions in m.
    v = sim.velocities
    assert np.allclose(v[:, 2], -9.81 * sim.time, rtol=1e-9)
    assert np.allclose(v[:, :2], 0.0)
    drop = z0 - sim.by_id(sim.positions)[:, 2]
    assert np.allclose(drop, 0.5 * 9.81 * sim.time**2, rtol=1e-2)
    assert np.allclose(sim.forces, 0.0)  # no contacts; gravity is not in `forces`
    summary = sim.summary
    assert summary["steps"] == 200 and summary["final"]["contact_count"] == 0
    ke = 0.5 * np.sum(sim.masses * np.sum(v**2, axis=1))
    assert summary["final"]["kinetic_energy"] == pytest.approx(ke, rel=1e-6)


def test_array_shapes_dtypes_and_read_only(pour):
    sim = micpdem.Simulation(pour)
    n = len(sim)
    assert n == 96
    for name in ("positions", "velocities", "angular_velocities", "forces", "torques"):
        a = getattr(sim, name)
        assert a.shape == (n, 3) and a.dtype == np.float64, name
        assert not a.flags.writeable and not a.flags.owndata
        with pytest.raises(ValueError):
            a[0, 0] = 1.0
    assert sim.radii.shape == (n,) and np.all(sim.radii == 0.001)  # m
    assert np.allclose(sim.masses, 2500.0 * 4 / 3 * math.pi * 0.001**3)  # kg
    assert sim.ids.dtype == np.uint32 and sorted(sim.ids) == list(range(n))
    assert sim.clump_ids.dtype == np.int32 and np.all(sim.clump_ids == -1)
    assert sim.fixed.dtype == np.bool_ and not sim.fixed.any()
    assert sim.material_indices.dtype == np.uint16


def test_views_are_zero_copy_live_and_survive_resorting(pour):
    # Two lattices: ids 0-7 in the upper far corner, 8-15 in the lower near one, so that the
    # spatial re-sort at the first neighbour-list build (and every build: sort_interval = 1)
    # must permute the store whatever the cell order.
    glass = pour["particles"][0]
    pour["particles"] = [
        dict(glass, lower=[0.0062, 0.0062, 0.0090], upper=[0.0085, 0.0085, 0.0113]),
        dict(glass, lower=[0.0015, 0.0015, 0.0011], upper=[0.0038, 0.0038, 0.0034]),
    ]
    pour["simulation"]["sort_interval"] = 1
    sim = micpdem.Simulation(pour)
    assert len(sim) == 16 and np.array_equal(sim.ids, np.arange(16))
    address = sim._address("positions")
    p, ids = sim.positions, sim.ids
    assert p.__array_interface__["data"][0] == address
    assert np.shares_memory(p, sim.positions)
    assert ids.__array_interface__["data"][0] == sim._address("ids")
    sim.step(1)
    assert ids[0] >= 8  # re-sorted: a grain of the lower lattice is first now
    assert sim._address("positions") == address  # the store's arrays never move
    sim.step(2000)
    assert sim.summary["neighbor_list_builds"] >= 2
    assert sim._address("positions") == address
    # The old views are live: they show the current state in the current storage order.
    assert np.array_equal(p, sim.positions) and np.array_equal(ids, sim.ids)
    order = sim.order
    assert np.array_equal(sim.ids[order], np.arange(len(sim)))
    assert np.array_equal(sim.index_of([5, 7]), order[[5, 7]])
    assert np.array_equal(sim.by_id(sim.ids), np.arange(len(sim)))
    assert np.array_equal(sim.by_id(p), p[order])


def test_a_view_keeps_the_simulation_alive(pour):
    sim = micpdem.Simulation(pour)
    sim.step(10)
    expected = sim.positions.copy()
    view = sim.positions
    del sim
    gc.collect()
    assert np.array_equal(view, expected)
    assert isinstance(view.base, micpdem.Simulation)


def test_no_copy_for_100000_grains():
    scenario = {
        "simulation": {"name": "big", "time_step": 1e-6},
        "stop": {"max_steps": 1},
        "material": [{"name": "m", "density": 2600.0, "contact_modulus": 1e7,
                      "stiffness_ratio": 0.3, "friction_angle_deg": 30.0}],
        # 50 x 50 x 40 = 100 000 centres
        "particles": [{"type": "lattice", "material": "m", "lower": [0, 0, 0],
                       "upper": [0.098, 0.098, 0.078], "spacing": 0.002, "radius": 0.0009}],
    }
    sim = micpdem.Simulation(scenario)
    assert len(sim) == 100_000

    def rss_bytes():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * 4096

    views = [sim.positions for _ in range(50)]  # 50 copies would be 120 MB
    before = rss_bytes()
    views += [sim.velocities for _ in range(50)] + [sim.radii for _ in range(50)]
    after = rss_bytes()
    assert after - before < 8e6
    for v in views[:50]:
        assert v.__array_interface__["data"][0] == sim._address("positions")
        assert v.shape == (100_000, 3)
    assert views[50].__array_interface__["data"][0] == sim._address("velocities")


def test_set_velocity_and_fix(pour):
    del pour["wall"]
    sim = micpdem.Simulation(pour)
    sim.set_velocity([3, 4], [1.0, 0.0, 0.0])
    sim.set_velocity(5, np.array([[0.0, 2.0, 0.0]]))
    sim.set_angular_velocity([6], [0.0, 0.0, 10.0])
    v = sim.by_id(sim.velocities)
    assert np.array_equal(v[3], [1, 0, 0]) and np.array_equal(v[4], [1, 0, 0])
    assert np.array_equal(v[5], [0, 2, 0])
    assert np.array_equal(sim.by_id(sim.angular_velocities)[6], [0, 0, 10])
    with pytest.raises(ValueError, match="shape"):
        sim.set_velocity([1, 2], np.zeros((3, 3)))
    with pytest.raises(IndexError):
        sim.set_velocity([10_000], [0, 0, 0])
    with pytest.raises(IndexError):
        sim.fix([-1])
    sim.set_velocity([0], [0, 0, 0])
    sim.fix([0])
    assert sim.by_id(sim.fixed)[0] and sim.by_id(sim.fixed).sum() == 1
    z0 = sim.by_id(sim.positions)[0].copy()
    sim.step(100)
    assert np.array_equal(sim.by_id(sim.positions)[0], z0)  # fixed: gravity does not move it
    assert sim.by_id(sim.velocities)[1, 2] < 0
    sim.fix([0], False)
    sim.step(10)
    assert sim.by_id(sim.velocities)[0, 2] < 0


def test_contacts_and_bonds_arrays(bonded_pour):
    sim = micpdem.Simulation(bonded_pour)
    assert sim.bonds().size == 0 and not sim.bonded
    sim.run(until=0.0025)
    assert sim.bonded
    c = sim.contacts()
    assert c.size > 0
    for field in ("id_1", "id_2", "wall", "normal", "normal_force", "shear_force", "force",
                  "rolling_moment", "twist_moment", "bonded", "penetration"):
        assert field in c.dtype.names
    pairs, walls = c[c["wall"] < 0], c[c["wall"] >= 0]
    assert np.all(pairs["id_1"] < pairs["id_2"])
    assert np.all(walls["id_1"] == walls["id_2"])
    assert np.allclose(np.linalg.norm(c["normal"], axis=1), 1.0)
    assert np.allclose(c["force"], c["normal_force"][:, None] * c["normal"] + c["shear_force"])
    b = sim.bonds()
    assert b.size == sim.summary["bonds"]["created"] > 0
    assert np.all(b["intact"] == ~b["broken"])
    assert b["normal_stiffness"].min() > 0 and np.all(b["id_1"] < b["id_2"])
    bonded_pairs = {(int(x), int(y)) for x, y in zip(b["id_1"][b["intact"]], b["id_2"][b["intact"]])}
    flagged = {(int(x), int(y)) for x, y in zip(pairs["id_1"][pairs["bonded"]],
                                               pairs["id_2"][pairs["bonded"]])}
    assert flagged <= bonded_pairs
    cracks = sim.cracks()
    assert cracks.size == sim.summary["bonds"]["broken"]
    assert "mode" in cracks.dtype.names


def test_run_until_callback_and_stop(pour):
    sim = micpdem.Simulation(pour)
    seen = []
    reason = sim.run(until=50 * sim.time_step, callback=lambda s: seen.append(s.step_count),
                     every=10)
    assert reason == "until" and sim.step_count == 50
    assert seen == [10, 20, 30, 40, 50]
    reason = sim.run(steps=100, callback=lambda s: s.step_count < 80, every=15)
    assert reason == "callback" and sim.step_count == 80
    assert sim.run(use_stop=True) == "max_steps" and sim.step_count == 400  # [stop] max_steps
    pour["stop"] = {"max_time": 1.0}
    with pytest.raises(ValueError, match="until"):
        micpdem.Simulation(pour).run()


def test_gil_is_released_while_stepping(pour):
    sim = micpdem.Simulation(pour)
    worker = threading.Thread(target=sim.step, args=(3000,))
    count = 0
    worker.start()
    while worker.is_alive():
        count += 1
    worker.join()
    assert sim.step_count == 3000
    assert count > 1000  # this thread ran while the other stepped


def test_lab_test_scenarios_warn():
    with pytest.warns(RuntimeWarning, match="compression"):
        micpdem.Simulation(SOURCE_DIR / "tests/cli/ucs_small.toml")

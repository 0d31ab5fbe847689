"""Shared fixtures of the Python suite (run through CTest: python_api, python_cli, python_examples;
the environment gives PYTHONPATH=build/python and MICPDEM_EXECUTABLE)."""
import copy
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("MICPDEM_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))

# 4 x 4 x 6 = 96 beads of r = 1 mm falling onto a floor inside four planes: settles in a few
# thousand steps; contacts with walls and between grains within a few hundred.
POUR = {
    "simulation": {"name": "py-pour", "seed": 3, "local_damping": 0.2, "sort_interval": 2},
    "stop": {"max_steps": 400},
    "output": {"history_interval": 50, "particles_vtk": False, "contacts_vtk": False,
               "plots": False},
    "material": [{"name": "glass", "density": 2500.0, "contact_modulus": 1.0e7,
                  "stiffness_ratio": 0.3, "friction_angle_deg": 22.0,
                  "rolling_stiffness_coefficient": 0.5, "rolling_friction_coefficient": 0.05,
                  "normal_restitution": 0.6}],
    "particles": [{"type": "lattice", "material": "glass", "lower": [0.0015, 0.0015, 0.0011],
                   "upper": [0.0085, 0.0085, 0.0135], "spacing": 0.0023, "radius": 0.001,
                   "jitter": 0.0001}],
    "wall": [
        {"name": "floor", "type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1],
         "material": "glass"},
        {"name": "x0", "type": "plane", "point": [0, 0, 0], "normal": [1, 0, 0],
         "material": "glass"},
        {"name": "x1", "type": "plane", "point": [0.01, 0, 0], "normal": [-1, 0, 0],
         "material": "glass"},
        {"name": "y0", "type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
         "material": "glass"},
        {"name": "y1", "type": "plane", "point": [0, 0.01, 0], "normal": [0, -1, 0],
         "material": "glass"},
    ],
}


@pytest.fixture
def pour():
    """A fresh copy of the small pour scenario (dict)."""
    return copy.deepcopy(POUR)


@pytest.fixture
def bonded_pour():
    """The pour with explicit bonds created mid-run (t = 2 ms) between touching grains."""
    s = copy.deepcopy(POUR)
    s["bonds"] = {"parameters": "explicit", "create_at_time": 0.002, "normal_cohesion": 1e5,
                  "shear_cohesion": 1e5, "contact_modulus": 1e7, "stiffness_ratio": 0.3,
                  "friction_angle_deg": 22.0, "interaction_distance_factor": 1.2}
    return s

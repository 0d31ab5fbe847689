"""micpdem from Python: scenarios, simulations stepped in-process, full runs and their results.

    import micpdem
    sc = micpdem.load_scenario("examples/01_pour/pour.toml")    # or a dict of tables
    sim = micpdem.Simulation(sc, threads=2)
    sim.step(1000)
    z = sim.positions[:, 2]                                   # zero-copy, read-only, storage order
    res = micpdem.run("examples/03_heap/heap_small.toml", out="results/heap")   # the CLI's procedure

SI units throughout (m, s, kg, N, N m, rad). API and units: docs/python.md.
"""
from __future__ import annotations

import csv as _csv
import json
import os
import pathlib
import shutil
import subprocess
import tempfile
import uuid
from typing import Any, Mapping, Optional, Union

import numpy as np

# libgomp reads its wait policy when it is loaded (with _core): a short spin, as the micpdem
# program sets for itself, so that a waiting thread does not take a busy machine's cores.
if "OMP_WAIT_POLICY" not in os.environ and "GOMP_SPINCOUNT" not in os.environ:
    os.environ["GOMP_SPINCOUNT"] = "1000"

from . import _core
from ._core import Scenario, ScenarioError
from ._toml import ConversionError, to_toml

__all__ = [
    "Scenario",
    "ScenarioError",
    "RunError",
    "Simulation",
    "Result",
    "load_scenario",
    "scenario_toml",
    "run",
    "read_results",
    "read_csv",
    "executable",
    "__version__",
]

__version__ = _core.version
git_revision = _core.git_revision

PathLike = Union[str, os.PathLike]

#: Name under which a dict scenario appears in messages (its folder is ``base_dir``).
DICT_NAME = "<dict>"


class RunError(RuntimeError):
    """``micpdem run`` failed during the run (exit code 1); ``result`` holds what it wrote."""

    def __init__(self, message: str, result: Optional["Result"] = None):
        super().__init__(message)
        self.result = result


def scenario_toml(table: Mapping[str, Any]) -> str:
    """The TOML text of a scenario given as a dict (what load_scenario(dict) validates)."""
    try:
        return to_toml(dict(table))
    except ConversionError as e:
        raise ScenarioError(f"{DICT_NAME}: {e}") from None


def load_scenario(source: Union[PathLike, Mapping[str, Any], Scenario],
                  base_dir: Optional[PathLike] = None) -> Scenario:
    """Reads and validates a scenario: a path to a .toml file, or a dict of its tables.

    A dict is turned into TOML text and goes through the same loader as a file (same validation,
    same one-line messages, which name it "<dict>"); relative paths in it (particle files, bond
    tables) resolve against ``base_dir`` (default: the current folder). Raises ScenarioError.
    """
    if isinstance(source, Scenario):
        return source
    if isinstance(source, Mapping):
        text = scenario_toml(source)
        name = DICT_NAME if base_dir is None else os.path.join(os.fspath(base_dir), DICT_NAME)
        scenario = _core.load_scenario_text(text, name)
        scenario._toml_text = text
        scenario._base_dir = os.fspath(base_dir) if base_dir is not None else None
        return scenario
    if isinstance(source, (str, os.PathLike)):
        scenario = _core.load_scenario_file(os.fspath(source))
        scenario._toml_text = None
        scenario._base_dir = None
        return scenario
    raise TypeError(f"load_scenario: a path or a dict, not {type(source).__name__}")


class Simulation(_core.Simulation):
    """One DEM scene built from a scenario (path, dict or Scenario), stepped in this process.

    Stepping does what ``micpdem run`` does for a scenario without lab tests: bonds are created
    before the first step at or after [bonds] create_at_time (with [bonds] time_step), so the
    state hash after ``step(n)`` equals the CLI's after ``--max-steps n`` at any thread count.
    Lab tests ([heap], [compression], [triaxial], [slump], [damage]) are not driven here: use
    micpdem.run() for them. Particle arrays are read-only zero-copy views in storage order.
    """

    def __init__(self, scenario: Union[PathLike, Mapping[str, Any], Scenario], threads: int = 1):
        self.scenario = load_scenario(scenario)
        super().__init__(self.scenario, threads)
        if self.scenario.lab_tests:
            import warnings

            warnings.warn(
                f"{self.scenario.file}: {', '.join(self.scenario.lab_tests)} not driven by "
                "Simulation.step()/run(); micpdem.run() runs the full procedure",
                RuntimeWarning, stacklevel=2)

    def by_id(self, array: np.ndarray) -> np.ndarray:
        """A storage-order array (positions, radii, ...) reordered by particle id (a copy)."""
        return np.asarray(array)[self.order]

    def __repr__(self) -> str:
        return (f"<micpdem.Simulation '{self.scenario.name}': {len(self)} particles, "
                f"t = {self.time:.6g} s, step {self.step_count}>")


# Bond break modes of Simulation.cracks()["mode"].
BREAK_MODES = {0: "none", 1: "tension", 2: "shear", 3: "moment"}


def executable() -> str:
    """The ``micpdem`` program that run() starts: $MICPDEM_EXECUTABLE, else the one built next to
    this package (build/micpdem), else the first on PATH."""
    env = os.environ.get("MICPDEM_EXECUTABLE")
    if env:
        return env
    try:
        from ._build_info import EXECUTABLE_RELATIVE
    except ImportError:
        EXECUTABLE_RELATIVE = None
    if EXECUTABLE_RELATIVE:
        candidate = (pathlib.Path(__file__).resolve().parent / EXECUTABLE_RELATIVE).resolve()
        if candidate.is_file():
            return str(candidate)
    found = shutil.which("micpdem")
    if found:
        return found
    raise FileNotFoundError("micpdem program not found: build it (scripts/build.sh) or set "
                            "MICPDEM_EXECUTABLE")


def _column(values: list[str]) -> np.ndarray:
    try:
        return np.array([float(v) if v != "" else np.nan for v in values], dtype=float)
    except ValueError:
        return np.array(values, dtype=str)


def read_csv(path: PathLike, dataframe: Optional[bool] = None):
    """A result CSV as {column: numpy array} (or a pandas DataFrame when pandas is installed and
    ``dataframe`` is not False). Column names drop the unit ("time [s]" -> "time"); the units
    are in the ``units`` attribute (dict) / ``DataFrame.attrs["units"]``."""
    with open(path, newline="") as f:
        rows = [r for r in _csv.reader(f) if r and not r[0].startswith("#")]
    if not rows:
        columns: dict[str, np.ndarray] = {}
        units: dict[str, str] = {}
    else:
        header = [h.strip() for h in rows[0]]
        names, units = [], {}
        for h in header:
            name, _, unit = h.partition(" [")
            names.append(name)
            units[name] = unit.rstrip("]") if unit else ""
        body = rows[1:]
        columns = {n: _column([r[k].strip() if k < len(r) else "" for r in body])
                   for k, n in enumerate(names)}
    if dataframe is None or dataframe:
        try:
            import pandas as pd
        except ImportError:
            if dataframe:
                raise
        else:
            df = pd.DataFrame(columns)
            df.attrs["units"] = units
            return df
    return _Table(columns, units)


class _Table(dict):
    """{column: array} with the units of each column in ``units``."""

    def __init__(self, columns, units):
        super().__init__(columns)
        self.units = units


class Result:
    """The content of a result folder of ``micpdem run``.

    summary: summary.json as a dict; history: history.csv (read_csv); tables: every other CSV by
    file stem (heap_profile, compression, triaxial, cracks, ...), read when first asked;
    folder: the path; files: the names in it; stdout/stderr: the program's output.
    """

    def __init__(self, folder: PathLike, stdout: str = "", stderr: str = "",
                 returncode: Optional[int] = None):
        self.folder = pathlib.Path(folder)
        self.stdout, self.stderr, self.returncode = stdout, stderr, returncode
        summary = self.folder / "summary.json"
        self.summary: dict = json.loads(summary.read_text()) if summary.is_file() else {}
        self._tables: dict = {}

    @property
    def files(self) -> list[str]:
        return sorted(p.name for p in self.folder.iterdir())

    @property
    def history(self):
        return self.table("history")

    @property
    def tables(self) -> dict:
        return {p.stem: self.table(p.stem) for p in sorted(self.folder.glob("*.csv"))}

    def table(self, name: str):
        if name not in self._tables:
            path = self.folder / f"{name}.csv"
            if not path.is_file():
                raise KeyError(f"{name}.csv: not in {self.folder}")
            self._tables[name] = read_csv(path)
        return self._tables[name]

    @property
    def state_hash(self) -> Optional[str]:
        return self.summary.get("state_hash")

    def __repr__(self) -> str:
        return (f"<micpdem.Result {self.folder}: {self.summary.get('status', '?')}, "
                f"{self.summary.get('stop_reason', '?')}>")


def read_results(folder: PathLike) -> Result:
    """A result folder written earlier (micpdem run / sweep case) as a Result."""
    return Result(folder)


def run(scenario: Union[PathLike, Mapping[str, Any], Scenario], out: Optional[PathLike] = None,
        threads: int = 1, max_steps: Optional[int] = None, base_dir: Optional[PathLike] = None,
        timeout: Optional[float] = None, overwrite: bool = False, resume: bool = False) -> Result:
    """Runs the full procedure of ``micpdem run`` (bonds, lab tests, outputs, plots) in a child
    process and returns the result folder's content.

    scenario: a path, a dict (written to a temporary file in ``base_dir``, default the current
    folder, so that its relative paths resolve as in load_scenario) or a Scenario; out: the
    result folder (default: a new temporary folder, kept); threads: OpenMP threads; max_steps:
    overrides [stop] max_steps; overwrite: replace the results of an earlier run in ``out``
    (``--overwrite``: a folder holding another run's results is refused otherwise); resume:
    continue the run in ``out`` from its checkpoint.bin (``--resume``, docs/reliability.md: the
    same scenario, bit for bit as if it had not stopped). Raises ScenarioError (bad input, exit
    code 2) or RunError.
    """
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ScenarioError(f"threads = {threads!r}: must be an integer >= 1")
    if resume and (out is None or overwrite):
        raise ScenarioError("resume = True needs out = the folder of the run to continue, "
                            "and excludes overwrite")
    text = None
    if isinstance(scenario, Mapping):
        text = scenario_toml(scenario)
    elif isinstance(scenario, Scenario):
        text = getattr(scenario, "_toml_text", None)
        if text is None:
            scenario = scenario.file
        elif base_dir is None:
            base_dir = getattr(scenario, "_base_dir", None)
    out = pathlib.Path(out) if out is not None else pathlib.Path(tempfile.mkdtemp(prefix="micpdem-"))
    temporary = None
    if text is not None:
        folder = pathlib.Path(base_dir) if base_dir is not None else pathlib.Path.cwd()
        temporary = folder / f".micpdem-{uuid.uuid4().hex[:12]}.toml"
        temporary.write_text(text)
        path = str(temporary)
    else:
        path = os.fspath(scenario)
    command = [executable(), "run", path, "--out", str(out), "--threads", str(threads), "--quiet"]
    if max_steps is not None:
        command += ["--max-steps", str(int(max_steps))]
    if overwrite:
        command.append("--overwrite")
    if resume:
        command.append("--resume")
    try:
        proc = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    finally:
        if temporary is not None:
            temporary.unlink(missing_ok=True)
    if text is not None and out.is_dir():
        (out / "scenario.toml").write_text(text)
    errors = [line[len("error: "):] for line in proc.stderr.splitlines() if line.startswith("error: ")]
    message = errors[-1] if errors else proc.stderr.strip().splitlines()[-1:] or [""]
    message = message if isinstance(message, str) else message[0]
    if temporary is not None:
        message = message.replace(str(temporary), DICT_NAME)
    if proc.returncode == 2:
        raise ScenarioError(message)
    result = Result(out, proc.stdout, proc.stderr, proc.returncode)
    if proc.returncode != 0:
        raise RunError(f"micpdem run failed (exit code {proc.returncode}): {message}", result)
    return result

"""The plugin guide's example distribution, as printed in docs/plugins.md, installs and runs.

Every fenced code block of the guide whose preceding paragraph starts with a backquoted path
(``granflow-my-law/setup.cfg`` ...) is a file of the example. The test writes those files out,
pip-installs the distribution into a directory of its own, and runs granflow in a subprocess that
has only that directory added to its path: ``granflow plugins`` must list the law, the tangential
sub-model and the cell with their distribution's name, and ``granflow run`` must run the paper's bed
with the law, on the compiled backend (a fresh kernel cache, so the law is compiled) and on numpy,
with the sub-model on grain_base (a frictional run: skipped while ``granflow.simulation`` cannot
run friction yet), and the example's own config in the cell on both backends, which must agree.
The example's conformance tests (``check_cell`` among them) must pass.
"""
import configparser
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "plugins.md"
PAPER_CONFIG = ROOT / "configs" / "sheikh2015.yaml"
LAW = "tsuji"
"""The example law's ``name``, as the guide uses it in YAML."""
LAW_CLASS = "granflow_my_law.law.Tsuji"
SUBMODEL = "overlap_spring"
"""The example tangential sub-model's ``name``."""
SUBMODEL_CLASS = "granflow_my_law.friction.OverlapSpring"
SUBMODEL_YAML = f"{{type: {SUBMODEL}, stiffness: 1.0e9, damping: 1.0e-3, friction: 0.5}}"
CELL = "annulus"
"""The example cell's ``name``."""
CELL_CLASS = "granflow_my_law.cell.Annulus"
CELL_CONFIG = "granflow-my-law/examples/annulus.yaml"
"""The guide's config of a run in the cell."""

_FENCE = re.compile(r"^```[^\n`]*\n(.*?)^```[ \t]*$", re.S | re.M)
_PATH = re.compile(r"`([\w.-]+(?:/[\w.-]+)+)`")


def guide_files(text):
    """``{path: content}`` of the fenced blocks whose preceding paragraph starts with a
    backquoted path and ends with a colon."""
    files = {}
    for match in _FENCE.finditer(text):
        before = text[:match.start()].rstrip("\n")
        paragraph = before[before.rfind("\n\n") + 2:] if "\n\n" in before else before
        named = _PATH.match(paragraph)
        if named and paragraph.rstrip().endswith(":"):
            path = named.group(1)
            assert path not in files, f"{path} is named twice in {GUIDE.name}"
            files[path] = match.group(1)
    return files


def test_guide_names_every_file_of_the_example():
    files = guide_files(GUIDE.read_text(encoding="utf-8"))
    assert {Path(p).parts[0] for p in files} == {"granflow-my-law"}, sorted(files)
    assert set(files) >= {"granflow-my-law/pyproject.toml", "granflow-my-law/setup.cfg",
                          "granflow-my-law/granflow_my_law/__init__.py",
                          "granflow-my-law/granflow_my_law/plugin.py",
                          "granflow-my-law/granflow_my_law/law.py",
                          "granflow-my-law/granflow_my_law/friction.py",
                          "granflow-my-law/granflow_my_law/cell.py", CELL_CONFIG,
                          "granflow-my-law/tests/test_annulus.py"}, sorted(files)


def _offline_build_possible():
    """Whether setuptools here can build a wheel without fetching anything: it needs the
    ``wheel`` package, or setuptools >= 70.1 (which has ``bdist_wheel`` itself)."""
    return importlib.util.find_spec("setuptools") is not None and (
        importlib.util.find_spec("wheel") is not None
        or importlib.util.find_spec("setuptools.command.bdist_wheel") is not None)


def _pip_install(source, target):
    command = [sys.executable, "-m", "pip", "install", "--no-deps", "--no-input", "--quiet", "--target",
               str(target), str(source)]
    if _offline_build_possible():
        command.insert(4, "--no-build-isolation")  # offline: this environment's setuptools builds it
    # otherwise pip builds in isolation, fetching the guide's build requirements (setuptools>=64,
    # wheel) from the configured index: a venv made by python3.11 -m venv has setuptools 65.5 and
    # no wheel, which cannot build a wheel
    result = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, f"{' '.join(command)}\n{result.stdout}\n{result.stderr}"


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(site directory, distribution name, the environment a granflow subprocess runs in)."""
    tmp = tmp_path_factory.mktemp("plugin_guide")
    for path, content in guide_files(GUIDE.read_text(encoding="utf-8")).items():
        (tmp / path).parent.mkdir(parents=True, exist_ok=True)
        (tmp / path).write_text(content, encoding="utf-8")
    setup = configparser.ConfigParser()
    setup.read(tmp / "granflow-my-law" / "setup.cfg", encoding="utf-8")
    site = tmp / "site"
    _pip_install(tmp / "granflow-my-law", site)
    env = dict(os.environ, GRANFLOW_CACHE_DIR=str(tmp / "cache"),
               PYTHONPATH=os.pathsep.join([str(site), *filter(None, [os.environ.get("PYTHONPATH")])]))
    return site, setup["metadata"]["name"], env


def granflow(env, cwd, *args):
    result = subprocess.run([sys.executable, "-m", "granflow.cli", *args], capture_output=True, text=True,
                            env=env, cwd=cwd, timeout=240)
    assert result.returncode == 0, f"granflow {' '.join(args)} exited {result.returncode}:\n{result.stderr}"
    return result


def test_installed_example_is_listed_with_its_distribution(installed, tmp_path):
    site, distribution, env = installed
    assert (site / "granflow_my_law" / "law.py").is_file()
    lines = granflow(env, tmp_path, "plugins").stdout.splitlines()
    assert [line.split() for line in lines if line.split()[:1] == [LAW]] == [[LAW, distribution, LAW_CLASS]]
    assert distribution == "granflow-my-law"
    listed = [line.split() for line in lines if line.split()[:1] == [SUBMODEL]]
    assert listed == [[SUBMODEL, distribution, SUBMODEL_CLASS]]
    tangential = lines.index("tangential models:")
    assert tangential < [line.split()[:1] for line in lines].index([SUBMODEL]) < lines.index("rolling models:")
    assert [line.split() for line in lines if line.split()[:1] == [CELL]] == [[CELL, distribution, CELL_CLASS]]
    assert lines.index("cells:") < [line.split()[:1] for line in lines].index([CELL]) < lines.index("diagnostics:")


@pytest.mark.parametrize("backend, contacts", [
    # the default backend compiles the plugin law (numba, where installed), damping calibrated
    ("auto", [f"contacts.grain_grain={{type: {LAW}, stiffness: 1.47e7, restitution: 0.68, reference_velocity: 0.54}}"]),
    # every pair type the plugin's, damping given (the reference velocity sets dt: auto)
    ("numpy", [f"contacts.{pair}={{type: {LAW}, stiffness: 1.47e7, damping: 0.05, reference_velocity: 0.54}}"
               for pair in ("grain_grain", "grain_wall", "grain_base")]),
])
def test_installed_example_runs_the_paper_bed_from_yaml(installed, tmp_path, backend, contacts):
    import xarray as xr

    _, _, env = installed
    output = tmp_path / "x.nc"
    overrides = [arg for override in [*contacts, "run.duration=0.01", "run.settle=0", "output.interval=1e-3",
                                      f"run.backend={backend}"] for arg in ("--set", override)]
    result = granflow(env, tmp_path, "run", str(PAPER_CONFIG), "-o", str(output), *overrides)
    assert "could not be compiled" not in result.stderr, result.stderr
    ran_on = re.search(r"steps of dt = \S+ s \((\w+)\)", result.stdout).group(1)
    assert ran_on == ("numpy" if backend == "numpy" or importlib.util.find_spec("numba") is None else "numba")
    with xr.open_dataset(output) as ds:
        assert ds.sizes["time"] >= 10 and bool(ds["time"].notnull().all())
        resolved = yaml.safe_load(ds.attrs["config"])["contacts"]
    pairs = [override.split("=", 1)[0].split(".")[1] for override in contacts]
    assert all(resolved[pair]["type"] == LAW for pair in pairs), resolved  # the file records its laws


def test_example_conformance_tests_pass(installed, tmp_path):
    """The guide's ``tests/test_my_law.py`` and ``tests/test_annulus.py`` (``check_cell`` on the
    cell, as the installed plugin registers it), run by pytest against the installed distribution."""
    site, _, env = installed
    tests = site.parent / "granflow-my-law" / "tests"
    assert any(tests.glob("test_*.py")), "the guide names no test file of the example"
    numba_required = ["-W", "error:granflow.testing:UserWarning"] if importlib.util.find_spec("numba") else []
    result = subprocess.run([sys.executable, "-m", "pytest", "-v", "-p", "no:cacheprovider", *numba_required,
                             str(tests)], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=400)
    assert result.returncode == 0, result.stdout + result.stderr
    assert re.search(r"test_annulus\.py::test_annulus_conforms PASSED", result.stdout), result.stdout


def test_installed_example_cell_runs_on_both_backends(installed, tmp_path):
    """The guide's ``examples/annulus.yaml``, a few thousand steps of fast grains (a frame every
    ~60 steps): the numpy and the compiled runs (the plugin's primitive compiled into a fresh
    kernel) agree, the grains touch the new wall, the core, and the file records the cell."""
    import xarray as xr

    site, _, env = installed
    config = site.parent / CELL_CONFIG
    runs = {}
    for backend in ("numpy", "numba") if importlib.util.find_spec("numba") else ("numpy",):
        output = tmp_path / f"{backend}.nc"
        overrides = [arg for override in ["run.duration=1.0e-3", "run.settle=0", "output.interval=2.0e-5",
                                          "grains.initial_speed=1.0", f"run.backend={backend}"]
                     for arg in ("--set", override)]
        result = granflow(env, tmp_path, "run", str(config), "-o", str(output), *overrides)
        assert re.search(r"steps of dt = \S+ s \((\w+)\)", result.stdout).group(1) == backend, result.stdout
        with xr.open_dataset(output) as ds:
            runs[backend] = ds.load()
    reference = runs["numpy"]
    cell = yaml.safe_load(reference.attrs["config"])["cell"]
    assert cell["type"] == CELL
    steps = 1.0e-3 / reference.attrs["time_step"]
    assert 2000 < steps < 10_000 and reference.sizes["time"] == 51
    x, radius = reference["position"].values, reference["grain_radius"].values  # m, (time, grain, xyz) and (grain,)
    gap = np.hypot(x[..., 0], x[..., 1]) - radius - cell["inner_radius"]  # m, < 0: overlapping the core
    assert (gap < 0.0).sum() >= 3, "no grain touched the core"
    assert float(reference["dissipated_energy_grain_wall_normal"]) > 0.0
    if "numba" in runs:
        compiled = runs["numba"]["position"].values
        assert np.abs(compiled - x).max() <= 1e-9 * np.abs(x).max()
        assert float(runs["numba"]["dissipated_energy_grain_wall_normal"]) == pytest.approx(
            float(reference["dissipated_energy_grain_wall_normal"]), rel=1e-9)


def _friction_not_run_yet():
    """Why the simulation cannot run a frictional bed yet (None when it can): built with a
    built-in tangential model, its Simulation must exist and its grains rotate. Only a refusal
    of friction (NotImplementedError, or a one-line error about friction) or a state that does
    not rotate counts; any other failure is the test's failure."""
    from granflow.config import load_config
    from granflow.errors import InputError
    from granflow.simulation import Simulation

    config = load_config(PAPER_CONFIG, ["contacts.grain_base.tangential={type: linear_history, stiffness: 1.0e4, "
                                        "damping: 0.0, friction: 0.5}", "run.backend=numpy", "grains.count=2",
                                        "run.duration=1e-3", "run.settle=0", "output.interval=1e-3"])
    try:
        simulation = Simulation(config)
    except NotImplementedError as exc:
        return f"NotImplementedError: {exc}"
    except InputError as exc:
        if not re.search(r"friction|tangential|rolling|rotat", str(exc)):
            raise
        return f"{type(exc).__name__}: {exc}"
    if not simulation.state.rotating:
        return "its Simulation ignores the sub-models (the state does not rotate)"
    return None


def test_installed_example_sub_model_runs_a_frictional_bed(installed, tmp_path):
    """A very short run of the paper's bed with the guide's sub-model on grain_base (numpy, a few
    grains: only that the plugin's sub-model is taken up and the run file records it)."""
    import xarray as xr

    reason = _friction_not_run_yet()
    if reason is not None:
        pytest.skip(f"granflow.simulation does not run friction yet ({reason}); this test starts checking when "
                    f"the frictional kernel lands")
    _, _, env = installed
    output = tmp_path / "f.nc"
    overrides = [arg for override in [f"contacts.grain_base.tangential={SUBMODEL_YAML}", "grains.count=4",
                                      "run.duration=2e-3", "run.settle=0", "output.interval=1e-3",
                                      "run.backend=numpy"] for arg in ("--set", override)]
    granflow(env, tmp_path, "run", str(PAPER_CONFIG), "-o", str(output), *overrides)
    with xr.open_dataset(output) as ds:
        assert ds.sizes["time"] >= 3 and bool(ds["time"].notnull().all())
        assert np.isfinite(float(ds["dissipated_energy_grain_base_tangential"]))  # the sub-model's loss, J
        if "angular_velocity" in ds:  # the frames of rotating grains (granflow.io.export.run_frames.ROTATION)
            assert bool(np.isfinite(ds["angular_velocity"].values).all())
        resolved = yaml.safe_load(ds.attrs["config"])
    assert resolved["contacts"]["grain_base"]["tangential"]["type"] == SUBMODEL
    assert resolved["grains"]["inertia_factor"] == 0.4

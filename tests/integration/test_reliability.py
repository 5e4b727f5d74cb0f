"""Checkpoints, exact resume after kill -9, crash-safe output, plugin import failures."""
import os
import signal
import subprocess
import sys
import time
import types

import numpy as np
import pytest

import granflow.io.checkpoint as checkpoint
import granflow.registry
from granflow.cli import main
from tests.conftest import CONFIGS

PAPER = str(CONFIGS / "sheikh2015.yaml")
RUN = ["--set", "run.settle=0.2", "--set", "run.duration=1.5", "--set", "output.checkpoint_interval=0.05",
       "--set", "output.interval=2e-3"]


FRICTION = str(CONFIGS / "sheikh2015_friction.yaml")
ROLLING = [item for pair in ("grain_grain", "grain_wall", "grain_base") for item in
           ("--set", f"contacts.{pair}.rolling={{type: sds, stiffness: 2.0e3, damping: 1.0e-4, friction: 0.05}}")]
"""Rolling on every pair type of the frictional bed: the kernel the other frictional tests compile."""


def run_cli(*argv, config=PAPER):
    return subprocess.Popen([sys.executable, "-m", "granflow.cli", "run", config, *argv], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


SHORT = ["--set", "run.settle=0.05", "--set", "run.duration=0.3"]
"""The frictional and species cases run shorter (the suite's time; what they add is carried state, not duration)."""


SPECIES = ["--set", "grains=[{name: small, count: 34, radius: {distribution: lognormal, median: 2.0e-3, sigma: 0.1, "
           "min: 1.6e-3, max: 2.4e-3}, mass: 6.74e-6}, {name: large, count: 3, radius: 3.5e-3, density: 1300.0}]"]
"""Two species, one with per-grain radii drawn from each replica's seed."""


@pytest.mark.parametrize("config, replicas, extra", [(PAPER, 1, []), (FRICTION, 2, ROLLING + SHORT),
                                                     (PAPER, 2, SPECIES + SHORT)],
                         ids=["one", "friction-replicas", "species-replicas"])
def test_kill_9_then_resume_equals_uninterrupted_run(tmp_path, config, replicas, extra):
    """Bit for bit, with contact histories and rotation too (the frictional bed), and with
    species of drawn radii."""
    import xarray as xr

    whole, killed = tmp_path / "whole.nc", tmp_path / "killed.nc"
    run = [*RUN, "--set", f"run.replicas={replicas}", *extra]
    assert run_cli("-o", str(whole), *run, config=config).wait() == 0
    process = run_cli("-o", str(killed), *run, config=config)
    target = checkpoint.checkpoint_path(killed)
    deadline = time.time() + 120
    while not target.exists() and time.time() < deadline:  # settle checkpoints come first
        time.sleep(0.01)
    while time.time() < deadline:  # wait until the measurement has checkpointed at least once
        if target.exists() and checkpoint.read_checkpoint(killed)["accumulators"][4]:
            break
        time.sleep(0.01)
    still_running = process.poll() is None
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert still_running, "the run ended before it could be killed"
    with xr.open_dataset(killed) as partial:  # crash-safe: the file opens with every flushed frame
        assert partial.time.size >= 2 and "mean_heat_flux" not in partial
    assert main(["run", config, "-o", str(killed), *run, "--resume"]) == 0
    with xr.open_dataset(whole) as a, xr.open_dataset(killed) as b:
        assert a.time.size == b.time.size
        for name in a.variables:
            assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name


def test_resume_without_checkpoint_is_bad_input(tmp_path, capsys):
    assert main(["run", PAPER, "-o", str(tmp_path / "none.nc"), "--resume"]) == 2
    assert "no checkpoint" in capsys.readouterr().err


def test_interrupted_checkpoint_write_keeps_the_previous_one(tmp_path, monkeypatch):
    out = tmp_path / "x.nc"
    checkpoint.write_checkpoint(out, {"value": 1})

    def torn_dump(obj, handle, protocol):
        handle.write(b"\x80\x05partial")
        raise OSError("disk full")  # the process dies in the middle of the write

    monkeypatch.setattr(checkpoint.pickle, "dump", torn_dump)
    with pytest.raises(OSError):
        checkpoint.write_checkpoint(out, {"value": 2})
    monkeypatch.undo()
    assert checkpoint.read_checkpoint(out)["value"] == 1


def test_plugin_that_fails_to_import_is_named(monkeypatch, capsys):
    def broken_load():
        raise ImportError("No module named 'fancy_dem'")

    entry = types.SimpleNamespace(name="fancy", value="fancy_dem.plugin", load=broken_load,
                                  dist=types.SimpleNamespace(name="granflow-fancy"))
    monkeypatch.setattr(granflow.registry, "entry_points", lambda group: [entry])
    granflow.registry.get_registry.cache_clear()
    try:
        assert main(["plugins"]) == 2
    finally:
        granflow.registry.get_registry.cache_clear()
    err = capsys.readouterr().err
    assert "'fancy'" in err and "fancy_dem.plugin" in err and "granflow-fancy" in err and err.count("\n") == 1


def test_duplicate_component_name_is_an_error():
    from granflow.contact import Hertz
    from granflow.errors import PluginError
    from granflow.hookspecs import hookimpl

    plugin = types.SimpleNamespace(granflow_contact_laws=hookimpl(lambda: [Hertz]))
    with pytest.raises(PluginError, match="duplicate contact law name 'hertz'"):
        granflow.registry.build_registry(extra_plugins=[plugin])



def test_runs_in_threads_write_what_runs_one_at_a_time_write(tmp_path, load_paper):
    """Runs sharing a process (a dask worker's threads, an in-process cluster) write their
    files through one netCDF lock while another thread keeps reading finished files (a sweep's
    client does): each thread's file equals the same run done alone. netCDF-C is not
    thread-safe: without the lock this crashes the process."""
    import threading
    from concurrent.futures import ThreadPoolExecutor

    from granflow.io.netcdf_reader import read_dataset
    from granflow.simulation import Simulation

    names = ("position", "velocity", "base_work")

    def run(seed, directory):
        path = directory / f"seed{seed}.nc"
        config = load_paper("grains.count=10", "run.settle=0.0", "run.duration=0.02", "output.interval=2e-4",
                            f"run.seed={seed}")
        Simulation(config).run(output=path, progress=False)
        return read_dataset(path, names)[1]

    seeds = range(1, 5)
    (tmp_path / "alone").mkdir()
    (tmp_path / "threads").mkdir()
    alone = [run(seed, tmp_path / "alone") for seed in seeds]
    running = threading.Event()
    running.set()

    def keep_reading():
        reads = 0
        while running.is_set():
            read_dataset(tmp_path / "alone" / "seed1.nc", names)
            reads += 1
        return reads

    with ThreadPoolExecutor(1) as readers, ThreadPoolExecutor(2) as runners:
        reader = readers.submit(keep_reading)
        threaded = list(runners.map(run, seeds, [tmp_path / "threads"] * len(seeds)))
        running.clear()
        assert reader.result() > 0
    for one, other in zip(alone, threaded):
        for name, variable in one.items():
            np.testing.assert_array_equal(variable.value, other[name].value, err_msg=name)

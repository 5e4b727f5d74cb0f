"""``granflow sweep``: points, local pool and dask execution, resume, failed points, configs."""
import argparse
import csv
import math
import os

import numpy as np
import pytest
import yaml

import granflow.registry
from granflow.analysis.sweep import expand, load_sweep
from granflow.cli import main as cli_main
from granflow.commands import sweep as command
from granflow.errors import ConfigError
from granflow.io import NetcdfWriter
from tests.conftest import CONFIGS, PAPER_MASS, PAPER_STIFFNESS

FAST = {"run.duration": 0.004, "run.settle": 0.0, "grains.count": 10, "output.interval": 1.0e-3,
        "diagnostics": [{"type": "heat_flux"}, {"type": "collision_typing"}]}
"""Fixed overrides that make a point a few milliseconds of a 10-grain bed."""


def write_sweep(tmp_path, **sections):
    """A sweep file in ``tmp_path`` on the paper's bed (base given relative to it)."""
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump({"base": os.path.relpath(CONFIGS / "sheikh2015.yaml", tmp_path), **sections},
                                   sort_keys=False))
    return path


def run(*argv):
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    return command.main(parser.parse_args([str(arg) for arg in argv]))


def summary_csv(directory):
    with open(directory / "summary.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def test_sweep_runs_longest_first_and_writes_a_cf_summary(tmp_path, capsys):
    path = write_sweep(tmp_path, parameters={"driver.frequency": [100.0, 1000.0, 15.0]}, fixed=FAST)
    assert run(path, "-o", tmp_path / "out", "--workers", "1") == 0
    finished = [line.split("] ")[1].split(":")[0] for line in capsys.readouterr().out.splitlines()
                if line.startswith("[")]
    assert finished == ["point_002_driver.frequency=15", "point_000_driver.frequency=100",
                        "point_001_driver.frequency=1000"]  # lowest frequency first
    assert sorted(p.name for p in (tmp_path / "out").glob("point_*")) == [f"{name}.nc" for name in sorted(finished)]
    import xarray as xr

    with xr.open_dataset(tmp_path / "out" / "summary.nc") as ds:
        assert ds.sizes == {"point": 3}
        assert list(ds.status.values) == ["done"] * 3
        assert ds.frequency.attrs["units"] == "Hz" and ds.mean_heat_flux.attrs["units"] == "W m-2"
        assert all("long_name" in ds[name].attrs for name in ds.variables)
        assert np.allclose(ds["driver_frequency"], [100.0, 1000.0, 15.0])
        assert np.allclose(ds.base_amplitude, math.sqrt(2) * 0.54 / (2 * math.pi * ds.frequency))
        assert np.all(ds.measurement_time > 0) and np.all(np.isfinite(ds.mean_heat_flux))
    rows = summary_csv(tmp_path / "out")
    assert [row["status"] for row in rows] == ["done"] * 3 and float(rows[2]["frequency"]) == 15.0


def test_resumed_sweep_runs_only_the_missing_point(tmp_path, capsys):
    path = write_sweep(tmp_path, parameters={"driver.frequency": [100.0, 1000.0, 15.0]}, fixed=FAST)
    out = tmp_path / "out"
    assert run(path, "-o", out, "--workers", "2") == 0
    kept = {p.name: p.stat().st_mtime_ns for p in out.glob("point_*.nc")}
    (out / "point_001_driver.frequency=1000.nc").unlink()
    del kept["point_001_driver.frequency=1000.nc"]
    capsys.readouterr()
    assert run(path, "-o", out, "--workers", "2") == 0
    output = capsys.readouterr().out
    assert "3 points: 1 to run, 2 already done" in output and "point_001_driver.frequency=1000: q =" in output
    assert {name: (out / name).stat().st_mtime_ns for name in kept} == kept
    assert [row["status"] for row in summary_csv(out)] == ["done"] * 3
    assert run(path, "-o", out, "--workers", "2", "--set", "run.threads=2") == 0  # threads change no result
    assert "3 points: 0 to run, 3 already done" in capsys.readouterr().out
    assert run(path, "-o", out, "--workers", "2", "--set", "run.duration=0.005") == 0  # a changed config reruns
    assert "3 to run, 0 already done" in capsys.readouterr().out
    attributes, _ = NetcdfWriter().read_dataset(out / "point_000_driver.frequency=100.nc", ())
    assert yaml.safe_load(attributes["config"])["run"]["threads"] == 1  # auto: one per worker


def test_failed_points_are_reported_and_the_others_finish(tmp_path, capsys):
    path = write_sweep(tmp_path, parameters={"run.dt": ["auto", 2.0e-5]},
                       variants={"ok": {}, "bad": {"grains.count": 0}},
                       fixed={**FAST, "run.duration": 0.03, "grains.initial_speed": 1.0})
    assert run(path, "-o", tmp_path / "out", "--workers", "2") == 3
    output = capsys.readouterr().out
    rows = {row["name"]: row for row in summary_csv(tmp_path / "out")}
    assert rows["point_000_ok_run.dt=auto"]["status"] == "done"
    coarse = rows["point_001_ok_run.dt=2e-05"]
    assert coarse["status"] == "failed" and coarse["message"].startswith("NumericalError: numerical guard")
    for name in ("point_002_bad_run.dt=auto", "point_003_bad_run.dt=2e-05"):
        assert rows[name]["message"] == "ConfigError: grains.count: must be >= 1, got 0"
    assert "warning: run.dt = 2e-05 s exceeds" in output and "1 of 4 points done" in output
    assert sorted(p.name for p in (tmp_path / "out").glob("point_*")) == ["point_000_ok_run.dt=auto.nc"]


def test_sweep_of_runs_without_collision_typing_prints_the_columns_they_have(tmp_path, capsys):
    path = write_sweep(tmp_path, parameters={"driver.frequency": [100.0]},
                       fixed={**FAST, "diagnostics": [{"type": "heat_flux"}]})
    assert run(path, "-o", tmp_path / "out", "--workers", "1") == 0
    header, line = capsys.readouterr().out.splitlines()[-3:-1]
    assert header.split() == ["point", "f", "(Hz)", "a", "(m)", "Gamma", "q", "(W", "m-2)", "±", "se", "coll.",
                              "T", "(s)", "status"]
    assert line.startswith("point_000_driver.frequency=100 ") and line.endswith(" done") and "nan" not in line
    [row] = summary_csv(tmp_path / "out")
    assert math.isfinite(float(row["mean_heat_flux"])) and not any(name.startswith("fraction_type") for name in row)


PLUGIN = '''"""A plugin diagnostic with a summary column and a timing option, for test_sweep.py."""
import attrs

from granflow.config.fields import number
from granflow.diagnostics import Column, Diagnostic, TimingOption
from granflow.hookspecs import hookimpl

FRAMES = Column("frames_seen", "i4", "1", "output intervals the diagnostic saw")


@attrs.define
class FrameCounter(Diagnostic):
    name = "frame_counter"
    window: float = number(0.0, doc="s", minimum=0)
    _frames: int = attrs.field(default=0, init=False)

    @classmethod
    def summary_columns(cls):
        return (FRAMES,)

    @classmethod
    def timing_options(cls):
        return (TimingOption("measure", "window", in_periods=False),)

    def record(self, interval):
        self._frames += 1

    def results(self):
        return {FRAMES.name: FRAMES.variable(self._frames)}


@hookimpl
def granflow_diagnostics():
    return [FrameCounter]
'''


@pytest.fixture
def frame_counter_plugin(tmp_path, monkeypatch):
    """The PLUGIN module installed as an entry point of a distribution on sys.path, so that the
    sweep's spawned workers (which inherit sys.path) find it as the parent does."""
    site = tmp_path / "site"
    (site / "granflow_frame_counter-0.1.dist-info").mkdir(parents=True)
    (site / "granflow_frame_counter.py").write_text(PLUGIN)
    (site / "granflow_frame_counter-0.1.dist-info" / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: granflow-frame-counter\nVersion: 0.1\n")
    (site / "granflow_frame_counter-0.1.dist-info" / "entry_points.txt").write_text(
        "[granflow.plugins]\nframe_counter = granflow_frame_counter\n")
    monkeypatch.syspath_prepend(str(site))
    granflow.registry.get_registry.cache_clear()
    yield
    granflow.registry.get_registry.cache_clear()


def test_plugin_diagnostic_columns_and_timing_options(tmp_path, frame_counter_plugin):
    diagnostics = [{"type": "heat_flux"}, {"type": "frame_counter"}]
    path = write_sweep(tmp_path, parameters={"driver.frequency": [100.0, 1000.0]},
                       fixed={**FAST, "diagnostics": diagnostics})
    assert run(path, "-o", tmp_path / "out", "--workers", "1") == 0
    import xarray as xr

    with xr.open_dataset(tmp_path / "out" / "summary.nc") as ds:
        assert ds.frames_seen.attrs == {"units": "1", "long_name": "output intervals the diagnostic saw"}
        assert list(ds.frames_seen.values) == [4, 4]  # 4 ms measured in 1 ms intervals
    assert [row["frames_seen"] for row in summary_csv(tmp_path / "out")] == ["4", "4"]
    timed = write_sweep(tmp_path, parameters={"driver.frequency": [100.0]},
                        fixed={"diagnostics": diagnostics}, timing={"measure": {"cycles": 50, "minimum": 0.1}})
    [point] = expand(load_sweep(timed))
    assert point.config.diagnostics[0].min_cycles == 50 and point.config.diagnostics[1].window == 0.5


@pytest.mark.parametrize("sections, override", [
    ({"parameters": {"driver.frequency": [15.0, 100.0]}}, "driver.frequency"),
    ({"parameters": {"driver.frequency": [15.0, 100.0]}}, "driver"),
    ({"parameters": {"contacts.grain_base": [{"type": "hertz", "stiffness": 1.47e7}]}},
     "contacts.grain_base.stiffness"),
    ({"replicas": 2}, "run.seed"),
])
def test_set_of_a_swept_key_is_refused(tmp_path, capsys, sections, override):
    value = "{type: sine, frequency: 50.0, rms_velocity: 0.54}" if override == "driver" else "50"
    assert cli_main(["sweep", str(write_sweep(tmp_path, **sections)), "-o", str(tmp_path / "out"),
                     "--set", f"{override}={value}"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"granflow: error: --set {override}: the sweep sets ") and err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_output_that_is_a_file_is_refused(tmp_path, capsys):
    (tmp_path / "taken").write_text("")
    path = write_sweep(tmp_path, parameters={"driver.frequency": [100.0]}, fixed=FAST)
    assert cli_main(["sweep", str(path), "-o", str(tmp_path / "taken")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"granflow: error: {tmp_path / 'taken'}: exists and is not a directory")
    assert err.count("\n") == 1


def test_sweep_on_a_dask_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    path = write_sweep(tmp_path, parameters={"driver.frequency": [100.0, 1000.0]}, fixed=FAST)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", scheduler_port=0, dashboard_address=None) as cluster:
        assert run(path, "-o", tmp_path / "out", "--scheduler", cluster.scheduler_address) == 0
    assert [row["status"] for row in summary_csv(tmp_path / "out")] == ["done", "done"]


@pytest.mark.parametrize("sections, message", [
    ({"parameters": {"driver.frequency": {"start": 1.0, "stop": 2.0}}}, "parameters.driver.frequency.num: missing"),
    ({"parameters": {"driver.frequency": {"start": 0.0, "stop": 2.0, "num": 3, "spacing": "log"}}},
     "parameters.driver.frequency.start: must be > 0 with spacing: log"),
    ({"parameters": {"driver.frequency": 5.0}}, "parameters.driver.frequency: must be a non-empty list"),
    ({"parameters": {"driver..frequency": [1.0]}}, "parameters.driver..frequency: must be a dotted config key"),
    ({"frequencies": [1.0]}, "frequencies: unknown key"),
    ({"seeds": [1, 2], "replicas": 2}, "replicas: give seeds or replicas, not both"),
    ({"seeds": [1, 1]}, "seeds: lists a seed twice"),
    ({"fixed": {"run.duration": 1.0}, "timing": {"duration": {"cycles": 250}}},
     "fixed.run.duration: is also set by timing.duration"),
    ({"timing": {"interval": {"maximum": -1.0}}}, "timing.interval.maximum: must be > 0"),
    ({"variants": {"a/b": {}}}, "variants.a/b: a variant name may hold"),
    ({"base": "missing.yaml"}, "base: no such run config"),
])
def test_bad_sweep_config_names_the_key(tmp_path, sections, message):
    with pytest.raises(ConfigError) as caught:
        load_sweep(write_sweep(tmp_path, **sections))
    assert str(caught.value).startswith(message)


def test_replicas_and_timing_rules(tmp_path):
    timing = {"duration": {"cycles": 250, "minimum": 6.0}, "measure": {"cycles": 250, "minimum": 1.0},
              "interval": {"maximum": 2.0e-3}}
    path = write_sweep(tmp_path, parameters={"driver.frequency": [15.0, 20000.0]}, replicas=2, timing=timing)
    points = expand(load_sweep(path))
    assert [p.name for p in points][:2] == ["point_000_driver.frequency=15_replica=0",
                                            "point_001_driver.frequency=15_replica=1"]
    assert [p.config.run.seed for p in points] == [2015, 2016, 2015, 2016]
    assert points[0].config.run.duration == pytest.approx(250 / 15) and points[2].config.run.duration == 6.0
    assert [p.config.diagnostics[0].min_cycles for p in points[::2]] == [250, 20000]  # max(250 T, 1 s)
    assert points[0].config.output.interval == pytest.approx(1 / 15 / 64)  # T/64 is the largest T 2^n <= 2 ms
    assert points[2].config.output.interval == pytest.approx(32 / 20000)
    no_flux = expand(load_sweep(write_sweep(tmp_path, fixed={"diagnostics": []}, timing=timing)))
    assert no_flux[0].error == ("ConfigError: timing.measure: no diagnostic of the run config takes it "
                                "(add one of: heat_flux)")


@pytest.mark.parametrize("name, radius", [("sheikh2015_sweep.yaml", 2.3e-3), ("sheikh2015_r115_sweep.yaml", 1.15e-3)])
def test_shipped_frequency_sweeps(name, radius):
    points = expand(load_sweep(CONFIGS / name))
    frequencies = np.array([p.config.driver.frequency for p in points])
    assert np.allclose(frequencies, np.geomspace(15.0, 20000.0, 16))
    for point, f in zip(points, frequencies):
        config = point.config
        assert config.grains.species[0].radius == radius and config.driver.rms_velocity == 0.54
        assert config.run.duration >= 250 / f and config.run.settle >= 0.5
        heat_flux = config.diagnostics[0]
        assert (heat_flux.name, heat_flux.target_stderr, heat_flux.min_cycles) == ("heat_flux", 0.03, max(250, f))
        assert config.output.interval <= 2.0e-3
        assert math.log2(config.output.interval * f) == pytest.approx(round(math.log2(config.output.interval * f)))


def test_contact_law_comparison_linear_contact_time_matches_hertz():
    from granflow.contact.base import hertz_contact_time
    from granflow.contact.impact import impact

    points = {p.variant: p.config for p in expand(load_sweep(CONFIGS / "contact_law_comparison.yaml"))}
    assert {variant: config.contacts["grain_base"].law.name for variant, config in points.items()} == {
        "kuwabara_kono": "kuwabara_kono", "hertz": "hertz", "linear": "linear"}
    linear = impact(points["linear"].contacts["grain_base"].law, 0.54, PAPER_MASS)
    assert linear.restitution == pytest.approx(0.71, abs=1e-6)
    assert linear.contact_time == pytest.approx(hertz_contact_time(PAPER_STIFFNESS, PAPER_MASS, 0.54), rel=1e-3)

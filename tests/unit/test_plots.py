"""The study's figures, drawn from tiny synthetic summary and run files."""
import argparse
import math

import netCDF4
import numpy as np
import pytest
import yaml

from granflow.analysis import plots
from granflow.analysis.sweep import Column, RESULT_COLUMNS, write_summary
from granflow.commands import plot as command
from granflow.errors import InputError

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def synthetic_summary(directory, frequencies=(15.0, 100.0, 1000.0, 20000.0), radius=2.3e-3, variants=None):
    """A sweep summary in ``directory``: a plateau of 10 W m-2, 7 at 15 Hz, 0.5 at 20 kHz; one
    failed point, which the plots leave out."""
    directory.mkdir(parents=True, exist_ok=True)
    flux = {15.0: 7.0, 20000.0: 0.5}
    rows = [{"point": k, "name": f"point_{k:03d}", "variant": variant, "driver.frequency": f, "frequency": f,
             "grain_radius": radius, "mean_heat_flux": flux.get(f, 10.0), "mean_heat_flux_stderr": 0.3,
             "fraction_type_I": 0.7, "fraction_type_II": 0.2, "fraction_type_extended_II": 0.1, "status": "done"}
            for k, (variant, f) in enumerate((v, f) for v in (variants or [None]) for f in frequencies)]
    rows.append({"point": len(rows), "name": "failed", "frequency": 50.0, "grain_radius": radius, "status": "failed"})
    columns = [Column("point", "i4", "1", "index"), Column("name", "str", "1", "name"),
               *([Column("variant", "str", "1", "variant")] if variants else []),
               Column("driver.frequency", "f8", "Hz", "swept"), Column("frequency", "f8", "Hz", "frequency"),
               Column("grain_radius", "f8", "m", "radius"), *RESULT_COLUMNS, Column("status", "str", "1", "status")]
    return write_summary(rows, columns, directory, {"parameters": "driver.frequency"})[0]


def synthetic_run(path, frequency=15.0, grains=4, frames=400):
    """A run file with grains bouncing on a sine base, and one extended type II interaction."""
    time = np.linspace(0.0, 4.0 / frequency, frames)
    amplitude = math.sqrt(2) * 0.54 / (2 * math.pi * frequency)
    base = amplitude * (1 - np.sin(2 * math.pi * frequency * time))
    heights = base[:, None] + 2.3e-3 + np.abs(np.sin(np.outer(time, 40.0 + np.arange(grains)))) * 5e-3
    with netCDF4.Dataset(path, "w") as ds:
        ds.config = yaml.safe_dump({"driver": {"type": "sine", "frequency": frequency, "rms_velocity": 0.54}})
        for name, size in (("time", frames), ("grain", grains), ("xyz", 3), ("interaction", 3)):
            ds.createDimension(name, size)
        ds.createVariable("time", "f8", ("time",))[:] = time
        ds.createVariable("base_position", "f8", ("time",))[:] = base
        ds.createVariable("grain_radius", "f8", ("grain",))[:] = 2.3e-3
        position = np.zeros((frames, grains, 3))
        position[:, :, 2] = heights
        ds.createVariable("position", "f8", ("time", "grain", "xyz"))[:] = position
        for name, values in (("interaction_grain", [0, 1, 2]), ("interaction_start", [0.01, 0.05, 0.1]),
                             ("interaction_contact_time", [4e-5, 1e-4, 0.02]), ("interaction_type", [1, 2, 3])):
            ds.createVariable(name, "f8", ("interaction",))[:] = values


def synthetic_profiles(path, scale):
    with netCDF4.Dataset(path, "w") as ds:
        ds.createDimension("height_bin", 5)
        ds.createVariable("profile_height", "f8", ("height_bin",))[:] = np.linspace(1e-3, 9e-3, 5)
        ds.createVariable("granular_temperature", "f8", ("height_bin",))[:] = scale * np.array(
            [1.0, 0.8, 0.6, 0.5, np.nan])


def assert_png(path):
    assert path.read_bytes()[:8] == PNG_MAGIC and path.stat().st_size > 10_000


def test_flux_figure_from_two_summaries(tmp_path):
    summaries = [synthetic_summary(tmp_path / "r230"), synthetic_summary(tmp_path / "r115", radius=1.15e-3)]
    assert_png(plots.plot_flux(summaries, tmp_path / "fig1.png"))


def test_plateau_and_done_rows(tmp_path):
    table, parameters = plots.read_summary(synthetic_summary(tmp_path))
    assert parameters == ["driver.frequency"] and "failed" not in table["name"]
    assert plots.plateau_flux(table["frequency"], table["mean_heat_flux"]) == 10.0


def test_trajectory_figure(tmp_path):
    synthetic_run(tmp_path / "run.nc")
    assert_png(plots.plot_trajectories(tmp_path / "run.nc", tmp_path / "fig5.png", cycles=3))
    with pytest.raises(InputError, match="fewer than two frames"):
        plots.plot_trajectories(tmp_path / "run.nc", tmp_path / "none.png", start=10.0)


def test_contact_law_figure(tmp_path):
    summary = synthetic_summary(tmp_path, frequencies=(100.0,), variants=["kuwabara_kono", "hertz", "linear"])
    for k, scale in enumerate((0.01, 0.1, 0.012)):
        synthetic_profiles(tmp_path / f"point_{k:03d}.nc", scale)
    assert_png(plots.plot_contact_laws(summary, tmp_path / "laws.png"))
    with pytest.raises(InputError, match="no variants"):
        plots.plot_contact_laws(synthetic_summary(tmp_path / "plain"), tmp_path / "none.png")


def test_plot_command(tmp_path, capsys):
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    summary = synthetic_summary(tmp_path)
    assert command.main(parser.parse_args(["flux", str(summary), "-o", str(tmp_path / "fig1.png")])) == 0
    assert capsys.readouterr().out == f"wrote {tmp_path / 'fig1.png'}\n"
    with pytest.raises(InputError, match="missing.nc: no such file"):
        command.main(parser.parse_args(["trajectories", str(tmp_path / "missing.nc"), "-o", "x.png"]))

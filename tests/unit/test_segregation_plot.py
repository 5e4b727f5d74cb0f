"""The segregation figure (``granflow plot segregation``) from tiny synthetic run files."""
import netCDF4
import numpy as np
import pytest

from granflow.analysis.segregation_plot import plot_segregation
from granflow.cli import main as cli_main
from granflow.diagnostics.species_split import species_variable
from granflow.errors import InputError
from granflow.io.netcdf import write_variables
from granflow.variable import Variable
from tests.unit.test_plots import assert_png, synthetic_run


def segregation_run(path, intervals=20, replicas=None):
    """A run file (``synthetic_run``) with the segregation diagnostic's series: a small species
    at 4 mm and an intruder rising from 2 to 12 mm, which reaches its 8 mm level half way."""
    synthetic_run(path, diagnostics=("segregation",))
    time = 0.01 * np.arange(1, intervals + 1)
    heights = np.stack([np.full(intervals, 4e-3), np.linspace(2e-3, 12e-3, intervals)], axis=1)
    index = 2 * (heights[:, 1] - heights[:, 0]) / heights.sum(axis=1)
    variables = {"segregation_time": Variable(time, "s", "time", ("interval",)),
                 "species_height": species_variable(heights, "m", "height", ("small", "intruder"),
                                                    ("interval", "species")),
                 "segregation_index": Variable(index, "1", "index", ("interval",)),
                 "intruder_level": Variable(np.full(intervals, 8e-3), "m", "level", ("interval",)),
                 "intruder_rise_time": Variable(0.1, "s", "rise time")}
    if replicas:
        variables["species_height_per_replica"] = species_variable(
            np.stack([heights * (1 + 0.1 * r) for r in range(replicas)]), "m", "each", ("small", "intruder"),
            ("replica", "interval", "species"))
    with netCDF4.Dataset(path, "a") as ds:
        write_variables(ds, variables)
    return path


def test_segregation_figure(tmp_path):
    assert_png(plot_segregation(segregation_run(tmp_path / "run.nc"), tmp_path / "seg.png"))
    assert_png(plot_segregation(segregation_run(tmp_path / "replicas.nc", replicas=3), tmp_path / "replicas.png"))


def test_a_run_without_the_segregation_diagnostic_is_one_line_and_exit_2(tmp_path, capsys):
    synthetic_run(tmp_path / "plain.nc")
    with pytest.raises(InputError, match=r"no segregation_time \(a result of the segregation diagnostic"):
        plot_segregation(tmp_path / "plain.nc", tmp_path / "none.png")
    assert cli_main(["plot", "segregation", str(tmp_path / "plain.nc"), "-o", str(tmp_path / "none.png")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "segregation diagnostic" in error and not (tmp_path / "none.png").exists()
    assert cli_main(["plot", "segregation", str(tmp_path / "missing.nc"), "-o", str(tmp_path / "x.png")]) == 2
    assert cli_main(["plot", "segregation", str(segregation_run(tmp_path / "one.nc", intervals=1)),
                     "-o", str(tmp_path / "one.png")]) == 2
    assert "fewer than two output intervals" in capsys.readouterr().err

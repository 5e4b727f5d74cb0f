"""Measurement windows cut from a run's per-interval series (the low-frequency study's protocols)."""
import math

import netCDF4
import numpy as np
import pytest
import yaml

from granflow.analysis import low_frequency_plot as low
from granflow.analysis.protocol_windows import run_windows
from granflow.cli import main as cli_main
from granflow.errors import InputError
from tests.unit.test_plots import assert_png, synthetic_summary


def protocol_run(path, frequency=10.0, per_period=4, periods=276, replicas=2, interactions_per_period=50, scale=1.0):
    """A run file measured from t = 0 whose gross flux in interval k of replica r is
    scale * (k + 1000 r) W m-2, with output intervals of T / ``per_period`` and evenly spaced
    grain-base interactions."""
    period = 1.0 / frequency
    intervals = per_period * periods
    with netCDF4.Dataset(path, "w") as ds:
        ds.config = yaml.safe_dump({"driver": {"type": "sine", "frequency": frequency},
                                    "output": {"interval": period / per_period}, "run": {"settle": 0.0}})
        ds.createDimension("replica", replicas)
        ds.createDimension("interval", intervals)
        flux = scale * (np.arange(intervals)[None, :] + 1000.0 * np.arange(replicas)[:, None])
        ds.createVariable("heat_flux", "f8", ("interval",))[:] = flux.mean(axis=0)
        ds.createVariable("heat_flux_per_replica", "f8", ("replica", "interval"))[:] = flux
        count = interactions_per_period * periods
        ds.createDimension("interaction", count * replicas)
        starts = (np.arange(count) + 0.5) * period / interactions_per_period
        ds.createVariable("interaction_start", "f8", ("interaction",))[:] = np.tile(starts, replicas)
        ds.createVariable("interaction_replica", "i4", ("interaction",))[:] = np.repeat(np.arange(replicas), count)
    return path


def test_windows_of_whole_intervals_are_the_mean_flux_inside_them(tmp_path):
    windows = run_windows(protocol_run(tmp_path / "run.nc"))
    # replica r, intervals [a, b): mean k over them + 1000 r; mean over replicas adds 500
    assert windows["no settling, 25 T"] == pytest.approx((49.5 + 500.0, 500.0))
    assert windows["no settling, 25.5 T"][0] == pytest.approx(50.5 + 500.0)
    assert windows["settled 25 T, 250 T (reference)"][0] == pytest.approx((100 + 1099) / 2 + 500.0)
    # 500 interactions at 50 per period: 10 T = 40 intervals, from 0 and from 25 T; 200: 16 intervals
    assert windows["no settling, 500 collisions"][0] == pytest.approx(19.5 + 500.0)
    assert windows["settled 25 T, 200 collisions"][0] == pytest.approx((100 + 115) / 2 + 500.0)
    assert windows["settled 25 T, 500 collisions"][0] == pytest.approx((100 + 139) / 2 + 500.0)


def test_windows_that_cannot_be_cut_are_left_out(tmp_path):
    """Intervals of one period cannot end at 25.5 T; 500 interactions from 25 T need 10 T more at
    50 per period, past the 30 T measured."""
    windows = run_windows(protocol_run(tmp_path / "run.nc", per_period=1, periods=30))
    assert set(windows) == {"no settling, 25 T", "no settling, 500 collisions", "settled 25 T, 200 collisions"}


def test_bad_inputs_are_named(tmp_path):
    with pytest.raises(InputError, match="windows are cut for gross_heat_flux, net_heat_flux only"):
        run_windows(protocol_run(tmp_path / "run.nc"), "collision_heat_flux")
    with pytest.raises(InputError, match="no net_heat_flux_per_interval .*flux_estimators"):
        run_windows(tmp_path / "run.nc", "net_heat_flux")


def test_protocol_figure_and_table_from_a_sweep(tmp_path, capsys):
    summary = synthetic_summary(tmp_path, frequencies=(15.0, 100.0))
    protocol_run(tmp_path / "point_000.nc", frequency=15.0, scale=0.5)
    protocol_run(tmp_path / "point_001.nc", frequency=100.0)
    header, rows = low.protocol_rows(summary)
    assert header == ["window", "variant", "15 Hz", "100 Hz"]
    assert rows[0][:2] == ["no settling, 25 T", "r = 2.3 mm"] and rows[0][3] == "1.000 ± 0.000"
    assert len(rows) == 8 and all(math.isclose(float(row[2].split(" ")[0]), 0.5) for row in rows)
    figure = tmp_path / "protocol.png"
    assert cli_main(["plot", "protocol", str(summary), "-o", str(figure)]) == 0
    assert_png(figure)
    assert "| no settling, 25 T | r = 2.3 mm | 0.500 ±" in capsys.readouterr().out
    (tmp_path / "point_001.nc").unlink()
    assert cli_main(["plot", "protocol", str(summary), "-o", str(figure)]) == 2
    assert "the run file of point point_001 is missing" in capsys.readouterr().err

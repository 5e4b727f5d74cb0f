"""The low-frequency study's figure and table, from synthetic sweep summaries."""
import math

import numpy as np
import pytest

from granflow.analysis import low_frequency_plot as low
from granflow.cli import main as cli_main
from granflow.errors import InputError
from tests.unit.test_plots import assert_png, synthetic_summary


def test_ratio_to_the_reference_and_its_error(tmp_path):
    """The synthetic bed: 10 W m-2 on the plateau, 7 at 15 Hz, 0.5 at 20 kHz, each ± 0.3."""
    summary = synthetic_summary(tmp_path)
    [(label, frequencies, q, dq, ratio, error, extended)] = low.estimator_series(summary, "mean_heat_flux")
    assert label == "r = 2.3 mm" and list(frequencies) == [15.0, 100.0, 1000.0, 20000.0]
    np.testing.assert_allclose(ratio, [0.7, 1.0, 1.0, 0.05])
    np.testing.assert_allclose(error, [0.7 * math.hypot(0.3 / 7.0, 0.03), 0.0, math.hypot(0.03, 0.03),
                                       0.05 * math.hypot(0.6, 0.03)])
    np.testing.assert_allclose(extended, 10.0)
    np.testing.assert_allclose(q[1], 10.0) and np.testing.assert_allclose(dq[1], 0.3)


def test_variants_are_series_of_their_own_and_several_sweeps_are_named(tmp_path):
    one = synthetic_summary(tmp_path / "h1", variants=["a", "b"])
    two = synthetic_summary(tmp_path / "h2", radius=1.15e-3)
    header, rows = low.ratio_rows([one, two], ("mean_heat_flux",))
    assert [row[0] for row in rows] == ["h1: r = 2.3 mm, a, mean_heat_flux", "h1: r = 2.3 mm, b, mean_heat_flux",
                                        "h2: r = 1.15 mm, mean_heat_flux"]
    assert header[2] == "15 Hz" and rows[0][2] == "0.700 ± 0.037" and rows[0][1] == "10.000 ± 0.300"
    assert rows[0][-1] == "10.0"


def test_the_replica_error_is_used_where_the_summary_has_it():
    table = {"x_stderr": np.array([0.5, 0.5]), "x_replica_stderr": np.array([0.1, np.nan])}
    np.testing.assert_array_equal(low._errors(table, "x"), [0.1, 0.5])


def test_bad_input_names_what_is_missing(tmp_path):
    summary = synthetic_summary(tmp_path, frequencies=(15.0, 1000.0))
    with pytest.raises(InputError, match="no point at the reference frequency 100 Hz"):
        low.estimator_series(summary, "mean_heat_flux")
    with pytest.raises(InputError, match="no net_heat_flux .*flux_estimators"):
        low.estimator_series(summary, "net_heat_flux", reference=1000.0)


def test_command_draws_the_figure_and_prints_the_table(tmp_path, capsys):
    summary = synthetic_summary(tmp_path)
    figure = tmp_path / "lf.png"
    assert cli_main(["plot", "low-frequency", str(summary), "-o", str(figure), "--estimator", "mean_heat_flux"]) == 0
    assert_png(figure)
    out = capsys.readouterr().out
    assert "| r = 2.3 mm, mean_heat_flux | 10.000 ± 0.300 | 0.700 ± 0.037 |" in out and f"wrote {figure}" in out
    assert cli_main(["plot", "low-frequency", str(summary), "-o", str(figure)]) == 2
    assert "no gross_heat_flux" in capsys.readouterr().err

"""A small two-species bed (configs/binary_mixture.yaml shrunk) on the numpy backend: the
per-species results and the segregation series are written, read back and consistent with the
totals and with the frames; ``granflow plot segregation`` draws the file."""
import math

import numpy as np
import pytest

from granflow.cli import main as cli_main
from granflow.io.netcdf_reader import read_dataset
from tests.conftest import CONFIGS

SMALL_BED = ["run.backend=numpy", "run.settle=0.03", "run.duration=0.06", "run.dt=8.0e-6", "output.interval=0.005",
             "grains.species.0.count=30", "grains.species.1.count=6"]
"""36 grains for 0.09 s (11,250 steps of t_c / 20; on numpy, whose species tables the compiled backend
matches: tests/integration/test_species_bed.py)."""


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("species") / "mixture.nc"
    overrides = [argument for override in SMALL_BED for argument in ("--set", override)]
    assert cli_main(["run", str(CONFIGS / "binary_mixture.yaml"), "-o", str(path), *overrides]) == 0
    return path


@pytest.fixture(scope="module")
def results(run_file):
    return read_dataset(run_file)[1]


def test_per_species_results_sum_to_the_totals(results):
    names = "small large"
    for name in ("heat_flux_share_by_species", "mean_heat_flux_by_species", "grain_base_collisions_by_species",
                 "collisions_type_by_species", "energy_share_by_species", "number_density_by_species",
                 "species_height"):
        assert results[name].attributes["species"] == names, name
        assert "species" in results[name].dims, name
    assert results["grain_base_collisions"].value > 10  # the bed has landed: the shares rest on episodes
    assert float(results["heat_flux_share_by_species"].value.sum()) == pytest.approx(1.0)
    total = float(results["mean_heat_flux"].value)
    assert float(results["mean_heat_flux_by_species"].value.sum()) == pytest.approx(total)
    assert int(results["grain_base_collisions_by_species"].value.sum()) == int(results["grain_base_collisions"].value)
    counts = results["collisions_type_by_species"].value
    assert counts.sum(axis=0).tolist() == [int(results[f"collisions_type_{kind}"].value)
                                           for kind in ("I", "II", "extended_II")]
    np.testing.assert_allclose(results["number_density_by_species"].value.sum(axis=1),
                               results["number_density"].value, rtol=1e-12)


def test_segregation_series_match_the_frames(results):
    time, heights = results["segregation_time"].value, results["species_height"].value
    intervals = len(time)
    assert intervals == 12 and heights.shape == (intervals, 2) and results["segregation_index"].dims == ("interval",)
    frames = results["time"].value
    species, mass = results["grain_species"].value, results["grain_mass"].value
    amplitude = float(results["base_amplitude"].value)  # the sine base's mean position (z_b = a (1 - sin))
    for k, t in enumerate(time):
        z = results["position"].value[int(np.argmin(abs(frames - t))), :, 2] - amplitude
        for s in (0, 1):
            mine = species == s
            assert heights[k, s] == pytest.approx(float((mass[mine] * z[mine]).sum() / mass[mine].sum()), rel=1e-9)
    index = 2 * (heights[:, 1] - heights[:, 0]) / (heights[:, 0] + heights[:, 1])
    np.testing.assert_allclose(results["segregation_index"].value, index, rtol=1e-12)
    assert math.isfinite(float(results["final_segregation_index"].value))


def test_segregation_figure_of_the_run(run_file, tmp_path, capsys):
    assert cli_main(["plot", "segregation", str(run_file), "-o", str(tmp_path / "seg")]) == 0
    figure = tmp_path / "seg.png"
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and figure.stat().st_size > 10_000
    assert f"wrote {figure}" in capsys.readouterr().out

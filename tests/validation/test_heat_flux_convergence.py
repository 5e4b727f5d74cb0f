"""Long statistical checks (run with ``pytest --validation``): the 100 Hz heat flux does not
depend on the time step or the integrator beyond its standard error."""
import math

import pytest

from granflow.simulation import Simulation

pytestmark = pytest.mark.validation
MEASURE = ("run.settle=0.5", "run.duration=4.0", "output.interval=2e-3")


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    from granflow.config import load_config
    from tests.conftest import CONFIGS

    config = load_config(CONFIGS / "sheikh2015.yaml", list(MEASURE))
    return Simulation(config).run(output=tmp_path_factory.mktemp("ref") / "ref.nc")


def agree(a, b):
    """Whether two flux estimates agree within twice their combined standard error."""
    spread = math.hypot(a["mean_heat_flux_stderr"], b["mean_heat_flux_stderr"])
    return abs(a["mean_heat_flux"] - b["mean_heat_flux"]) <= 2 * spread, a["mean_heat_flux"], b["mean_heat_flux"], spread


@pytest.mark.parametrize("change", [("run.dt=1.6e-7",), ("integrator={type: gear}",)], ids=["half_dt", "gear"])
def test_flux_unchanged(load_paper, reference, tmp_path, change):
    other = Simulation(load_paper(*MEASURE, *change)).run(output=tmp_path / "other.nc")
    ok, a, b, spread = agree(reference, other)
    print(f"{change}: {b:.4g} vs {a:.4g} W m-2 (combined stderr {spread:.2g})")
    assert ok
    assert abs(other["energy_balance_residual"]) < 0.01

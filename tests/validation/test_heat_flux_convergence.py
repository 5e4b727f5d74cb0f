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


def test_stderr_is_conservative_against_the_scatter_of_replicas(load_paper, tmp_path):
    """The single-run standard error of the heat flux (block averaging within the run) does not
    understate the true error, measured as the scatter of 12 independent replicas (spread/√R).
    With R = 12 the scatter estimate is within ×(0.59–1.41) of the true error 95% of the time
    (χ², 11 degrees of freedom), so an estimator that is right or conservative gives a ratio
    below 1.6. (At 100 Hz it is about 0.3: the flux series is anticorrelated over 30–130 ms,
    beyond the block length at which the lag-1 test stops; see HeatFlux.)"""
    replicas = 12
    summary = Simulation(load_paper("run.settle=0.5", "run.duration=1.0", "output.interval=2e-3",
                                    f"run.replicas={replicas}")).run(output=tmp_path / "replicas.nc")
    within, between = summary["mean_heat_flux_stderr"], summary["mean_heat_flux_replica_stderr"]
    print(f"q = {summary['mean_heat_flux']:.4g} W m-2: stderr {within:.3g} (block averaging), "
          f"{between:.3g} (replica scatter), ratio {between / within:.2f}")
    assert between / within < 1.6
    assert max(abs(summary["energy_balance_residual_per_replica"])) < 0.01

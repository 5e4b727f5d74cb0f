"""The heat-flux estimators on real runs (compiled backend).

Issue 18's acceptance: on the printed model at 100 Hz the collision-based estimator,
Σ ½ m (v_out² − v_in²) over grain–base interactions, agrees with the net flux (base work minus
the grain–base contacts' dissipation) within their errors. And the identity behind it, on grains
that touch nothing but the base: per interaction ½ m Δv² + m g Δz is the base's work minus the
contact's dissipation, so collision_heat_flux_without_gravity is net_heat_flux to the step's
rounding. And a resumed run's estimates are the uninterrupted run's.
"""
import math

import pytest

from granflow.simulation import Simulation

ESTIMATORS = "diagnostics=[{type: heat_flux}, {type: collision_typing}, {type: flux_estimators}]"


@pytest.fixture(autouse=True)
def compiled():
    pytest.importorskip("numba")


def test_on_the_printed_model_at_100_hz_the_collision_flux_is_the_net_flux(load_paper, tmp_path):
    config = load_paper("run.backend=numba", "run.replicas=4", "run.settle=0.2", "run.duration=0.3",
                        "output.interval=1.0e-3", ESTIMATORS)
    summary = Simulation(config).run(tmp_path / "bed.nc", progress=False)
    collision, net = summary["collision_heat_flux"], summary["net_heat_flux"]
    assert summary["flux_interactions"] > 50 and 0 < net < summary["mean_heat_flux"]
    for error in ("_stderr", "_replica_stderr"):  # each run's own errors combined, and the replicas' scatter
        assert abs(collision - net) <= 2.0 * math.hypot(summary[f"collision_heat_flux{error}"],
                                                        summary[f"net_heat_flux{error}"]), error
    # paired, interval by interval, the difference is far smaller than either flux's error: the energy
    # a grain on the base passes on to grains it touches meanwhile (-0.7 ± 0.2 % over 4 × 2 s runs)
    assert abs(summary["collision_minus_net_heat_flux"]) < 0.02 * net
    assert summary["collision_minus_net_heat_flux"] == pytest.approx(collision - net, rel=1e-9, abs=1e-12)
    # short contacts: the work against gravity while touching the base is a thousandth of the flux
    assert 0 < summary["collision_lift_flux"] < 1e-3 * net
    assert summary["collision_heat_flux_first_episode"] == pytest.approx(collision, rel=0.05)
    assert summary["collision_spin_flux"] == 0.0  # frictionless grains do not rotate


def test_for_grains_touching_only_the_base_the_collision_flux_without_gravity_is_the_net_flux(load_paper, tmp_path):
    replicas = 4
    config = load_paper("run.backend=numba", f"run.replicas={replicas}", "grains.count=1", "grains.initial_speed=0.0",
                        "run.settle=0.0", "run.duration=0.4", "output.interval=1.0e-3", ESTIMATORS)
    simulation = Simulation(config)
    r = config.grains.species[0].radius
    base = simulation.driver.motion(0.0)[0]
    for k, replica in enumerate(simulation.replica_list):  # dropped from rest, 1 to 4 mm above the base
        simulation.state.position[replica.grains] = (0.0, 0.0, base + r + 1e-3 * (k + 1))
    summary = simulation.run(tmp_path / "grain.nc", progress=False)
    assert summary["flux_interactions"] >= 2
    complete = summary["collision_heat_flux_without_gravity"]
    assert complete - summary["collision_heat_flux"] == pytest.approx(summary["collision_lift_flux"], rel=1e-9)
    assert abs(complete - summary["net_heat_flux"]) < 2e-3 * summary["mean_heat_flux"]


def test_a_run_resumed_from_a_checkpoint_gives_the_same_estimates(load_paper, tmp_path):
    overrides = ("run.backend=numba", "run.replicas=2", "run.settle=0.05", "run.duration=0.1", "output.interval=0.001",
                 "output.checkpoint_interval=0.02", "diagnostics=[{type: heat_flux}, {type: flux_estimators}]")
    whole = Simulation(load_paper(*overrides)).run(tmp_path / "whole.nc", progress=False)
    cut = Simulation(load_paper(*overrides))
    measure, calls = cut._measure_interval, []

    def interrupted(steps):  # killed after 69 of the 100 intervals, past checkpoints in settling and measuring
        calls.append(steps)
        if len(calls) == 70:
            raise KeyboardInterrupt
        return measure(steps)

    cut._measure_interval = interrupted
    with pytest.raises(KeyboardInterrupt):
        cut.run(tmp_path / "cut.nc", progress=False)
    resumed = Simulation(load_paper(*overrides)).run(tmp_path / "cut.nc", progress=False, resume=True)
    assert whole["flux_interactions"] > 0
    for name in ("gross_heat_flux", "net_heat_flux", "collision_heat_flux", "collision_heat_flux_stderr",
                 "collision_lift_flux", "flux_interactions", "dissipation_rate_grain_base_normal"):
        assert resumed[name] == whole[name], name

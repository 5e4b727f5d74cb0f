"""One grain through the full DEM engine: known collision types, and the single-particle
analysis (paper eq. 2–6) reproduced by the engine."""
import numpy as np
import pytest

from granflow.analysis.single_particle import single_particle
from granflow.simulation import Simulation

ELASTIC = "{type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}"
V_B = 0.54  # RMS base velocity, m/s


def one_grain(load_bed, tmp_path, *overrides):
    config = load_bed("grains.count=1", "cell.side_wall=false", "run.settle=0", "output.interval=1e-4",
                        *(f"contacts.{pair}={ELASTIC}" for pair in ("grain_grain", "grain_wall", "grain_base")),
                        *overrides)
    simulation = Simulation(config)
    simulation.output = tmp_path / "one.nc"
    return simulation


@pytest.mark.parametrize("backend,ratio,expected_type", [("numba", 0.5, 1), ("numba", 1.0, 2), ("numpy", 1.0, 2)])
def test_engine_reproduces_single_particle_apparent_restitution(load_bed, tmp_path, ratio, expected_type):
    """No gravity, no side wall, 15 Hz: the grain starts on the base at t = 0 moving down (the
    numpy reference takes the two-episode case only: a single grain in contact is its slowest)."""
    simulation = one_grain(load_bed, tmp_path, "run.gravity=0", "run.duration=0.035",
                           "driver={type: sine, frequency: 15, rms_velocity: 0.54, phase: 0}")
    a = simulation.driver.a
    simulation.state.position[0] = [0.0, 0.0, a + simulation.config.grains.species[0].radius]
    simulation.state.velocity[0] = [0.0, 0.0, -ratio * V_B]
    summary = simulation.run(output=simulation.output)
    engine = simulation.state.velocity[0, 2] / (ratio * V_B)  # free flight afterwards: constant speed
    analysis = single_particle(ratio * V_B, 15.0, V_B)
    assert engine == pytest.approx(analysis.apparent_restitution, rel=1e-2)
    assert summary["interaction_episodes"].tolist() == [len(analysis.episodes)]
    assert summary["interaction_type"].tolist() == [expected_type]


def test_drop_on_static_base_is_one_type_one_interaction(load_bed, tmp_path):
    simulation = one_grain(load_bed, tmp_path, "driver={type: static}", "run.duration=0.02")
    simulation.state.position[0] = [0.0, 0.0, simulation.config.grains.species[0].radius + 0.001]
    simulation.state.velocity[0] = 0.0
    summary = simulation.run(output=simulation.output)
    assert summary["interaction_type"].tolist()[0] == 1 and summary["interaction_episodes"].tolist()[0] == 1


def test_grain_riding_on_a_gentle_base_is_extended(load_bed, tmp_path):
    # peak base acceleration a ω² below g: a grain resting on the base rides it, never leaving
    simulation = one_grain(load_bed, tmp_path, "run.duration=0.01",
                           "driver={type: sine, frequency: 15, amplitude: 5.0e-4}",
                           "contacts.grain_base={type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.71, "
                           "reference_velocity: 0.54}")
    d = simulation.driver
    resting = (simulation.config.grains.species[0].mass * simulation.config.run.gravity / 1.47e7) ** (2 / 3)  # static overlap
    simulation.state.position[0] = [0.0, 0.0, d.a + simulation.config.grains.species[0].radius - resting]
    simulation.state.velocity[0] = [0.0, 0.0, -d.a * d.omega]  # moving with the base at t = 0
    summary = simulation.run(output=simulation.output)
    assert summary["interaction_type"].tolist() == [3]
    assert summary["interaction_contact_time"][0] > 0.0099  # on the base throughout


BED_TIMES = {"numba": ("run.settle=0.3", "run.duration=0.5"), "numpy": ("run.settle=0.01", "run.duration=0.01")}
"""Settling and measurement of the 100 Hz bed per backend (the numpy reference is ~200x slower)."""


def test_energy_balance_closes_on_the_100_hz_bed(load_bed, backend, tmp_path):
    summary = Simulation(load_bed(*BED_TIMES[backend])).run(output=tmp_path / "bed.nc")
    assert summary["total_base_work"] > 0
    assert abs(summary["energy_balance_residual"]) < 0.01
    assert summary["mean_heat_flux"] == pytest.approx(summary["mean_base_power_per_area"], rel=1e-12)
    assert 0 < summary["mean_heat_flux_stderr"] < summary["mean_heat_flux"]
    assert summary["collisions_type_I"] > 0 and np.isfinite(summary["fraction_type_I"])
    density = summary["number_density"]
    assert np.sum(density) > 0 and np.nanmax(summary["granular_temperature"]) > 0

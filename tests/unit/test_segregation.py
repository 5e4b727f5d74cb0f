"""The segregation diagnostic and the per-species splits, on synthetic records."""
import math
import types

import numpy as np
import pytest

from granflow.config.species import species_from_dict
from granflow.diagnostics import CollisionTyping, HeatFlux, Profiles, Segregation
from granflow.diagnostics.segregation import default_pair, rise_time, segregation_index, species_heights
from granflow.diagnostics.species_split import group_totals, shares
from granflow.drive import Sine
from granflow.errors import ConfigError
from tests.unit.test_diagnostics import episode, fake_simulation

SMALL = {"name": "small", "count": 4, "radius": 1.0e-3, "density": 2500.0}
LARGE = {"name": "large", "count": 1, "radius": 3.0e-3, "density": 2500.0}


def species_simulation(*species, grain_species=None):
    """``fake_simulation`` (tests/unit/test_diagnostics.py) with a bed of these species (dicts):
    ``config.grains`` with species, names and count, and the state's species indices."""
    simulation = fake_simulation()
    built = tuple(species_from_dict(item, f"grains.{k}") for k, item in enumerate(species))
    index = np.repeat(np.arange(len(built)), [s.count for s in built]) if grain_species is None else grain_species
    simulation.config.grains = types.SimpleNamespace(species=built, names=tuple(s.name for s in built),
                                                     count=len(index))
    base = simulation.config.pair_models["grain_base"].table[0]  # every species meets the base with this model
    simulation.config.pair_models["grain_base"].table = (base,) * len(built)
    simulation.state.species = np.asarray(index)
    simulation.state.velocity = np.zeros((len(index), 3))
    simulation.state.angular_velocity = np.zeros((len(index), 3))
    return simulation


def record(end, z, species, mass=None, velocity=None):
    """An IntervalRecord-like record of grains at heights ``z`` (m) ending at ``end`` (s)."""
    z = np.asarray(z, dtype=float)
    position = np.zeros((len(z), 3))
    position[:, 2] = z
    state = types.SimpleNamespace(position=position, species=np.asarray(species),
                                  mass=np.ones(len(z)) if mass is None else np.asarray(mass, dtype=float),
                                  velocity=np.zeros((len(z), 3)) if velocity is None else np.asarray(velocity))
    return types.SimpleNamespace(start=end - 0.01, end=end, state=state)


def test_index_of_known_configurations():
    assert segregation_index(0.01, 0.01) == 0.0  # mixed: equal heights
    assert segregation_index(0.01, 0.03) == pytest.approx(1.0)  # b three times as high: 2 * 2 / 4
    assert segregation_index(0.03, 0.01) == pytest.approx(-1.0)  # the reverse
    assert segregation_index(0.0, 0.02) == pytest.approx(2.0)  # a on the base: the largest value
    assert math.isnan(segregation_index(0.0, 0.0))
    np.testing.assert_allclose(segregation_index([0.01, 0.02], [0.02, 0.02]), [2 / 3, 0.0])


def test_species_heights_are_mass_weighted_centres():
    heights = species_heights(np.array([1.0, 3.0, 10.0, 5.0]), np.array([1.0, 3.0, 2.0, 1.0]),
                              np.array([0, 0, 1, 0]), 3)
    assert heights[0] == pytest.approx((1 + 9 + 5) / 5) and heights[1] == 10.0 and math.isnan(heights[2])


def test_default_pair_is_smallest_and_largest_and_rise_time_is_the_first_crossing():
    built = [species_from_dict(item, "g") for item in (LARGE, SMALL, {**SMALL, "name": "also_small"})]
    assert default_pair(built) == (1, 0)
    assert default_pair([built[1], built[2]]) == (0, 1)  # a tie: the first and the last
    assert rise_time(np.array([0.1, 0.2, 0.3, 0.4]), [1, 2, 5, 3], [4, 4, 4, 4]) == 0.3
    assert math.isnan(rise_time(np.array([0.1, 0.2]), [1, 2], [4, 4]))


def test_segregation_diagnostic_heights_index_and_rise():
    simulation = species_simulation(SMALL, LARGE)
    simulation.driver, simulation.step_count, simulation.dt = Sine(frequency=15.0, amplitude=2e-3), 0, 1e-3
    diagnostic = Segregation(intruder="large")
    diagnostic.begin(simulation)
    base = 2e-3  # the sine base's mean position: its amplitude (z_b = a (1 - sin))
    small = [base + 1e-3, base + 3e-3, base + 5e-3, base + 7e-3]  # centre of mass 4 mm above the base
    for k, lift in enumerate((2e-3, 4e-3, 8e-3, 12e-3)):
        diagnostic.record(record(0.01 * (k + 1), [*small, base + lift], [0, 0, 0, 0, 1], mass=[1, 1, 1, 1, 27]))
    results = diagnostic.results()
    heights = results["species_height"]
    assert heights.dims == ("interval", "species") and heights.attributes["species"] == "small large"
    np.testing.assert_allclose(heights.value[:, 0], 4e-3)
    np.testing.assert_allclose(heights.value[:, 1], [2e-3, 4e-3, 8e-3, 12e-3])
    np.testing.assert_allclose(results["segregation_index"].value, [-2 / 3, 0.0, 2 / 3, 1.0])
    assert results["final_segregation_index"].value == pytest.approx(1.0)
    level = np.quantile([1e-3, 3e-3, 5e-3, 7e-3], 0.8)  # the surface estimate: 5.8 mm
    np.testing.assert_allclose(results["intruder_level"].value, level)
    assert results["intruder_rise_time"].value == pytest.approx(0.03)  # 8 mm is the first above 5.8 mm
    assert results["intruder_rise"].value == pytest.approx(10e-3)
    np.testing.assert_allclose(results["segregation_time"].value, [0.01, 0.02, 0.03, 0.04])


def test_a_fixed_rise_level_and_an_unknown_species_name():
    simulation = species_simulation(SMALL, LARGE)
    simulation.driver, simulation.step_count, simulation.dt = Sine(frequency=15.0, amplitude=2e-3), 0, 1e-3
    diagnostic = Segregation(intruder="large", rise_level=0.02)
    diagnostic.begin(simulation)
    diagnostic.record(record(0.01, [3e-3] * 4 + [0.012], [0, 0, 0, 0, 1]))
    assert math.isnan(diagnostic.results()["intruder_rise_time"].value)  # 10 mm above the base: below 20 mm
    with pytest.raises(ConfigError, match=r"diagnostics\.segregation\.intruder: unknown species 'nut'"):
        Segregation(intruder="nut").begin(simulation)


def test_group_totals_and_shares_sum_to_the_total():
    groups, weights = np.array([0, 2, 2, 1, 0]), np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    np.testing.assert_allclose(group_totals(groups, weights, 4), [6.0, 4.0, 5.0, 0.0])
    assert shares(groups, weights, 4).sum() == pytest.approx(1.0)
    assert np.isnan(shares(np.array([], int), np.array([]), 2)).all()


def test_heat_flux_shares_per_species_sum_to_the_total():
    # grains 0-3 small, 4 large; the large grain gets 6 of the 10 units of work
    simulation = species_simulation(SMALL, LARGE)
    diagnostic = HeatFlux()
    diagnostic.begin(simulation)
    for grain, work in ((0, 1e-7), (4, 4e-7), (3, 3e-7), (4, 2e-7)):
        e = episode(grain, 0.0, 1e-4, -0.5, 0.4, work=work)
        diagnostic.record(types.SimpleNamespace(start=0.0, end=0.01, base_work=work, dissipated=0.0, energy=0.0,
                                                episodes=e))
    results = diagnostic.results()
    share = results["heat_flux_share_by_species"]
    np.testing.assert_allclose(share.value, [0.4, 0.6])
    assert share.dims == ("species",) and share.attributes["species"] == "small large"
    assert results["mean_heat_flux_by_species"].value.sum() == pytest.approx(results["mean_heat_flux"].value)
    assert list(results["grain_base_collisions_by_species"].value) == [2, 2]
    assert results["grain_base_collisions_by_species"].value.sum() == results["grain_base_collisions"].value


def test_a_one_species_bed_writes_nothing_per_species():
    simulation = species_simulation(SMALL)
    for diagnostic in (HeatFlux(), CollisionTyping(), Profiles(height=0.01)):
        diagnostic.begin(simulation)
        if isinstance(diagnostic, Profiles):
            diagnostic.record(record(0.01, [1e-3, 2e-3, 3e-3, 4e-3], [0, 0, 0, 0]))
        else:
            diagnostic.record(types.SimpleNamespace(start=0.0, end=0.01, base_work=1e-7, dissipated=0.0, energy=0.0,
                                                    episodes=episode(0, 0.0, 1e-4, -0.5, 0.4)))
        names = set(diagnostic.results())
        assert not {name for name in names if "species" in name or name == "mean_vertical_velocity"}, names


def test_collision_types_per_species_sum_to_the_totals():
    simulation = species_simulation(SMALL, LARGE)
    diagnostic = CollisionTyping()
    diagnostic.begin(simulation)
    sequence = [episode(0, 0.0, 4e-5, -0.5, 0.4, work=1e-7),  # small: type I
                episode(4, 0.1, 0.1 + 4e-5, -0.5, 0.05, work=2e-7),  # large: type II (re-caught 2 ms later)
                episode(4, 0.1 + 2.04e-3, 0.1 + 2.08e-3, 0.05 - 9.81 * 2e-3, 0.3, work=3e-7),
                episode(1, 0.3, 0.3 + 4e-5, -0.5, 0.4, work=4e-7)]  # small: type I
    for e in sequence:
        diagnostic.record(types.SimpleNamespace(episodes=e))
    results = diagnostic.results()
    counts = results["collisions_type_by_species"].value
    assert counts.tolist() == [[2, 0, 0], [0, 1, 0]]
    assert counts.sum(axis=0).tolist() == [results[f"collisions_type_{k}"].value for k in ("I", "II", "extended_II")]
    np.testing.assert_allclose(results["energy_share_by_species"].value, [0.5, 0.5])
    within = results["heat_flux_share_type_by_species"].value
    np.testing.assert_allclose(within, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    overall = results["energy_share_by_species"].value @ within
    np.testing.assert_allclose(overall, [results[f"heat_flux_share_type_{k}"].value
                                         for k in ("I", "II", "extended_II")])
    np.testing.assert_allclose(results["fraction_type_by_species"].value.sum(axis=1), 1.0)


def test_profiles_per_species_sum_to_the_bed_profile():
    simulation = species_simulation(SMALL, LARGE)
    diagnostic = Profiles(bins=4, height=8e-3)
    diagnostic.begin(simulation)
    velocity = np.array([[0, 0, 1.0], [0, 0, -1.0], [0, 0, 0.5], [0, 0, 0.5], [0, 0, 2.0]])
    diagnostic.record(record(0.01, [1e-3, 1.5e-3, 3e-3, 5e-3, 5.5e-3], [0, 0, 0, 0, 1], velocity=velocity))
    results = diagnostic.results()
    each = results["number_density_by_species"]
    assert each.dims == ("height_bin", "species") and each.attributes["species"] == "small large"
    np.testing.assert_allclose(each.value.sum(axis=1), results["number_density"].value)
    assert each.value[2].tolist()[1] > 0 and each.value[2].tolist()[0] > 0  # both species in the 4-6 mm bin
    vz = results["mean_vertical_velocity_by_species"].value
    assert vz[0, 0] == 0.0 and vz[2, 0] == 0.5 and vz[2, 1] == 2.0 and math.isnan(vz[0, 1])
    temperature = results["granular_temperature_by_species"].value
    assert temperature[0, 0] == pytest.approx(1.0 / 3.0)  # v_z = +1, -1 about 0


def test_replicas_average_the_rise_time_over_those_that_rose():
    def one(rise_time_value):
        return {"intruder_rise_time": Segregation.summary_columns()[1].variable(rise_time_value)}

    combined = Segregation.combine([one(0.2), one(math.nan), one(0.4)])
    assert combined["intruder_rise_time"].value == pytest.approx(0.3)
    assert combined["intruder_risen_fraction"].value == pytest.approx(2 / 3)
    assert math.isnan(Segregation.combine([one(math.nan), one(math.nan)])["intruder_rise_time"].value)

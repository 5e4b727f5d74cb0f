"""Grain species in the config: the three forms of ``grains``, radius distributions, masses from
densities, per-species-pair contact models (of their own law and sub-model types too) and their
calibration, ``dt: auto`` over species pairs, polydisperse insertion, and one-line errors naming
the key."""
import math

import numpy as np
import pytest

from granflow.cli import main
from granflow.config import load_config
from granflow.config.contacts import pair_effective
from granflow.contact.impact import contact_time
from granflow.errors import ConfigError
from granflow.cells import Cylinder
from granflow.geometry import insert_grains
from granflow.timestep import AUTO_FRACTION, resolve_time_step
from tests.conftest import CONFIGS

SMALL = "{name: small, count: 30, radius: 1.0e-3, density: 1100.0}"
LARGE = "{name: large, count: 2, radius: 3.0e-3, density: 7800.0}"
MIXED_GRAIN_GRAIN = ("contacts.grain_grain.species={small-large: {type: linear, stiffness: 2.0e4, restitution: 0.6, "
                     "reference_velocity: 0.54}}")
MIXED_BASE = ("contacts.grain_base.species={large: {type: hertz, stiffness: 1.47e7, reference_velocity: 0.54, "
              "tangential: {type: linear_nohistory, damping: 0.02, friction: 0.3}}}")
"""Overrides of other law and sub-model types than their pair types'."""


def species_config(*overrides, grains=f"[{SMALL}, {LARGE}]"):
    """The paper's bed with two species (30 small, 2 large) in a wider cell."""
    return load_config(CONFIGS / "sheikh2015.yaml", [f"grains={grains}", "cell.radius=0.02", *overrides])


def test_a_single_mapping_keeps_its_plain_data():
    config = load_config(CONFIGS / "sheikh2015.yaml")
    assert list(config.to_dict()["grains"]) == ["count", "radius", "mass", "initial_speed", "packing"]
    assert config.grains.names == ("grains",) and config.grains.count == 40


def test_a_list_of_species_and_the_species_mapping_are_the_same_bed():
    listed = species_config()
    mapped = species_config(grains=f"{{species: [{SMALL}, {LARGE}], packing: 0.2}}")
    assert listed.grains.species == mapped.grains.species and listed.grains.count == 32
    assert load_config(CONFIGS / "sheikh2015.yaml", [f"grains={listed.to_dict()['grains']}",
                                                     "cell.radius=0.02"]).grains.species == listed.grains.species


def test_density_gives_each_grain_its_mass():
    small, large = species_config().grains.species
    assert small.reference_mass == pytest.approx(1100.0 * 4.0 / 3.0 * math.pi * 1e-9, rel=1e-15)
    radii = np.array([1e-3, 2e-3])
    assert np.allclose(large.masses(radii), 7800.0 * 4.0 / 3.0 * math.pi * radii**3, rtol=1e-15)


@pytest.mark.parametrize("radius, inside", [
    ("{distribution: uniform, min: 0.9e-3, max: 1.5e-3}", (0.9e-3, 1.5e-3)),
    ("{distribution: lognormal, median: 1.15e-3, sigma: 0.1, min: 0.9e-3, max: 1.5e-3}", (0.9e-3, 1.5e-3)),
    ("{distribution: lognormal, median: 1.15e-3, sigma: 0.05}", (0.0, math.inf))])
def test_distributions_draw_reproducible_radii_in_their_range(radius, inside):
    seeds = species_config(grains=f"[{{name: seeds, count: 2000, radius: {radius}, mass: 6.74e-6}}]").grains
    first, again = (seeds.draw(np.random.default_rng(7))[0] for _ in range(2))
    assert np.array_equal(first, again) and len(np.unique(first)) == 2000
    assert first.min() >= inside[0] and first.max() <= inside[1]
    assert np.median(first) == pytest.approx(seeds.species[0].reference_radius, rel=0.03)


def test_an_explicit_list_of_radii_sets_the_count():
    grains = species_config(grains="[{name: few, radius: [1.0e-3, 1.2e-3, 2.0e-3], mass: 1.0e-5}]").grains
    radius, mass, species = grains.draw(np.random.default_rng(0))
    assert grains.count == 3 and list(radius) == [1.0e-3, 1.2e-3, 2.0e-3] and list(species) == [0, 0, 0]
    assert grains.species[0].reference_radius == 1.2e-3


def test_each_species_pair_is_calibrated_at_its_own_effective_mass():
    config = species_config()
    table = config.pair_models["grain_grain"].table
    assert [entry.species for entry in table] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    small, large = config.grains.species
    assert table[1].effective_mass == pair_effective(small.reference_mass, large.reference_mass)
    assert table[1].effective_radius == pytest.approx(0.75e-3, rel=1e-15)
    dampings = [entry.contact.law.damping for entry in table]
    assert dampings[1] == dampings[2] and len({dampings[0], dampings[1], dampings[3]}) == 3
    assert len(config.pair_models["grain_base"].table) == 2


def test_a_species_override_gives_a_pair_its_own_model_and_round_trips():
    override = "{type: kuwabara_kono, stiffness: 2.0e7, restitution: 0.5, reference_velocity: 0.54}"
    config = species_config(f"contacts.grain_grain.species={{large-small: {override}}}",
                            f"contacts.grain_base.species={{large: {override}}}")
    table = config.pair_models["grain_grain"].table
    assert [entry.contact.law.stiffness for entry in table] == [1.47e7, 2.0e7, 2.0e7, 1.47e7]
    assert table[1].path == "contacts.grain_grain.species.large-small"
    assert [entry.contact.law.stiffness for entry in config.pair_models["grain_base"].table] == [1.47e7, 2.0e7]
    again = load_config(CONFIGS / "sheikh2015.yaml", [f"grains={config.to_dict()['grains']}", "cell.radius=0.02",
                                                      f"contacts={config.to_dict()['contacts']}"])
    assert again.pair_models == config.pair_models


def test_dt_auto_is_set_by_the_shortest_species_pair():
    config = species_config()
    times = [contact_time(entry.contact.law, entry.effective_mass, 0.54)
             for pair in ("grain_grain", "grain_wall", "grain_base") for entry in config.pair_models[pair].table]
    assert resolve_time_step(config) == min(times) / AUTO_FRACTION


def test_polydisperse_insertion_places_largest_first_without_overlap_in_the_cell():
    rng = np.random.default_rng(3)
    radius = np.concatenate([np.full(300, 1e-3), np.full(3, 4e-3), rng.uniform(1e-3, 2e-3, 100)])
    x = insert_grains(radius, Cylinder(radius=0.02), 0.0, 0.0, 0.2, np.random.default_rng(5))
    d = np.linalg.norm(x[:, None] - x[None], axis=2) - (radius[:, None] + radius[None])
    np.fill_diagonal(d, 1.0)
    assert d.min() >= 0.0
    assert (np.hypot(x[:, 0], x[:, 1]) + radius <= 0.02 + 1e-15).all() and (x[:, 2] - radius >= 0.0).all()


@pytest.mark.parametrize("grains, key, words", [
    (f"[{SMALL}, {SMALL}]", "grains.1.name", "used twice"),
    ("[{name: a, count: 3, radius: {distribution: uniform, min: 2.0e-3, max: 1.0e-3}, mass: 1.0e-6}]",
     "grains.0.radius.min", "above max"),
    ("[{name: a, count: 3, radius: {distribution: uniform, min: 0.0, max: 1.0e-3}, mass: 1.0e-6}]",
     "grains.0.radius.min", "must be > 0"),
    ("[{name: a, count: 3, radius: {distribution: lognormal, median: -1.0e-3, sigma: 0.1}, mass: 1.0e-6}]",
     "grains.0.radius.median", "must be > 0"),
    ("[{name: a, radius: [1.0e-3, -1.0e-3], mass: 1.0e-6}]", "grains.0.radius.1", "must be > 0"),
    ("[{name: a, count: 3, radius: [1.0e-3, 2.0e-3], mass: 1.0e-6}]", "grains.0.count", "does not match"),
    ("[{name: a, count: 3, radius: 1.0e-3, mass: 1.0e-6, density: 1000.0}]", "grains.0.mass", "both given"),
    ("[{name: a, count: 3, radius: 1.0e-3}]", "grains.0.mass", "neither given"),
    ("[{name: a-b, count: 3, radius: 1.0e-3, mass: 1.0e-6}]", "grains.0.name", "letters, digits"),
    ("{species: [], packing: 0.2}", "grains.species", "at least one"),
    ("[{name: a, count: 3, radius: {distribution: gamma}, mass: 1.0e-6}]", "grains.0.radius.distribution",
     "must be one of"),
])
def test_bad_species_are_one_line_naming_the_key(grains, key, words):
    with pytest.raises(ConfigError) as caught:
        species_config(grains=grains)
    assert caught.value.path == key and words in caught.value.message


@pytest.mark.parametrize("override, key, words", [
    ("contacts.grain_grain.species={small-huge: {type: hertz, stiffness: 1.0e7}}",
     "contacts.grain_grain.species.small-huge", "unknown species"),
    ("contacts.grain_wall.species={huge: {type: hertz, stiffness: 1.0e7}}",
     "contacts.grain_wall.species.huge", "unknown species"),
    ("contacts.grain_grain.species={small-large: {type: lineer, stiffness: 1.0e4}}",
     "contacts.grain_grain.species.small-large.type", "unknown contact law 'lineer'"),
    ("contacts.grain_grain.species={small-large: {type: linear, stiffness: 1.0e4, damping: 0.1, stiffnes: 3.0}}",
     "contacts.grain_grain.species.small-large.stiffnes", "unknown key"),
    ("contacts.grain_base.species={large: {type: hertz, stiffness: 1.0e7, restitution: 0.5, reference_velocity: 0.5}}",
     "contacts.grain_base.species.large.restitution", "no damping to calibrate"),
    ("contacts.grain_wall.species={small: {type: hertz, stiffness: 1.0e7, tangential: {type: sticky}}}",
     "contacts.grain_wall.species.small.tangential.type", "unknown tangential model 'sticky'"),
])
def test_bad_overrides_are_one_line_naming_the_key(override, key, words, capsys):
    with pytest.raises(ConfigError) as caught:
        species_config(override)
    assert caught.value.path == key and words in caught.value.message
    code = main(["validate", str(CONFIGS / "sheikh2015.yaml"), "--set", f"grains=[{SMALL}, {LARGE}]",
                 "--set", "cell.radius=0.02", "--set", override])
    err = capsys.readouterr().err
    assert code == 2 and key in err and err.count("\n") == 1


def test_an_override_may_change_the_law_and_sub_model_types():
    """Small-large linear among Kuwabara–Kono pairs (calibrated at its own m_eff), the large
    grains on the base frictional on a frictionless pair type: the grains rotate."""
    config = species_config(MIXED_GRAIN_GRAIN, MIXED_BASE)
    table = config.pair_models["grain_grain"].table
    assert [entry.contact.law.name for entry in table] == ["kuwabara_kono", "linear", "linear", "kuwabara_kono"]
    assert table[1].contact.calibrated and table[1].contact.law.damping > 0
    base = config.pair_models["grain_base"].contacts
    assert [contact.friction.active for contact in base] == [False, True] and config.rotating
    assert config.pair_models == species_config(f"contacts={config.to_dict()['contacts']}").pair_models


def test_validate_shows_each_overrides_law_and_sub_models(capsys):
    code = main(["validate", str(CONFIGS / "sheikh2015.yaml"), "--set", f"grains=[{SMALL}, {LARGE}]",
                 "--set", "cell.radius=0.02", "--set", MIXED_GRAIN_GRAIN, "--set", MIXED_BASE])
    out = capsys.readouterr().out
    assert code == 0
    assert "# grain_grain (small-large): linear law, damping = " in out and "calibrated for e = 0.6" in out
    assert "# grain_base (large): hertz law, tangential linear_nohistory\n" in out
    assert "      small-large:\n        type: linear\n" in out  # the resolved config, as a run stores it


def test_the_cli_reports_a_bad_species_on_one_line(capsys):
    code = main(["run", str(CONFIGS / "sheikh2015.yaml"), "--set", f"grains=[{SMALL}, {SMALL}]"])
    err = capsys.readouterr().err
    assert code == 2 and "grains.1.name" in err and err.count("\n") == 1


def test_overrides_address_a_species_by_name_or_position():
    config = species_config("grains.large.count=3", "grains.0.radius=1.5e-3")
    assert [(s.name, s.count, s.radius) for s in config.grains.species] == [("small", 30, 1.5e-3), ("large", 3, 3e-3)]
    with pytest.raises(ConfigError, match="grains.huge: no list item 'huge'"):
        species_config("grains.huge.count=3")


def test_a_run_file_gives_each_species_pairs_damping_nan_for_a_law_without_one():
    from granflow.io.layout import output_layout
    from granflow.simulation import Simulation

    config = species_config("run.backend=numpy", "contacts.grain_grain.species={small-large: {type: hertz, "
                                                 "stiffness: 1.47e7, reference_velocity: 0.54}}")
    damping = output_layout(Simulation(config))["attributes"]["calibrated_damping_grain_grain"]
    assert damping[0] > 0 and damping[3] > 0 and math.isnan(damping[1]) and math.isnan(damping[2])

"""Species pairs of several law or sub-model types in one pair type
(``granflow.kernels.species_variants``): the tables both backends take, the generated dispatch
and its digest, and the numpy reference's evaluation variant by variant."""
import numpy as np

from granflow.cache import source_digest
from granflow.contact.hertz import Hertz
from granflow.contact.linear import Linear
from granflow.contact.material import HertzMaterial
from granflow.kernels.contact_geometry import damping_power
from granflow.kernels.numba_backend import kernel_source, kernel_variants
from granflow.kernels.numpy_laws import PairLaw, SpeciesPairLaws
from granflow.kernels.species_variants import friction_tables, grouped, law_table
from tests.unit.test_species_config import MIXED_BASE, MIXED_GRAIN_GRAIN, species_config


def test_one_law_per_pair_type_keeps_its_plain_table():
    contacts = species_config().pair_models["grain_grain"].contacts
    assert np.array_equal(law_table(contacts), [contact.law.parameters() for contact in contacts])
    assert [table.shape for table in friction_tables(contacts)] == [(4, 0), (4, 0)]


def test_several_laws_pad_the_table_and_end_each_row_with_its_law_index():
    config = species_config(MIXED_GRAIN_GRAIN, MIXED_BASE)
    grain_grain, base = (law_table(config.pair_models[pair].contacts) for pair in ("grain_grain", "grain_base"))
    linear = config.pair_models["grain_grain"].table[1].contact.law
    assert grain_grain.tolist() == [[1.47e7, grain_grain[0, 1], 0.0], [*linear.parameters(), 1.0],
                                    [*linear.parameters(), 1.0], [1.47e7, grain_grain[3, 1], 0.0]]
    assert base[:, -1].tolist() == [0.0, 1.0] and base[1, :2].tolist() == [1.47e7, 0.0]  # hertz K, padded
    tangential, rolling = friction_tables(config.pair_models["grain_base"].contacts)
    assert tangential.tolist() == [[0.0, 0.0, 0.0], [0.02, 0.3, 1.0]] and rolling.shape == (2, 0)


def test_the_kernel_dispatches_on_the_law_index_and_its_digest_covers_every_law():
    config = species_config(MIXED_GRAIN_GRAIN, MIXED_BASE)
    law_classes, frictions, cell = kernel_variants(config)
    source, digest = kernel_source(law_classes, frictions, cell)
    for cls in (cls for classes in law_classes for cls in classes):
        digest_line = f"{cls.__module__}.{cls.__qualname__}, source {source_digest(cls.normal_force, cls.elastic_energy)}"
        assert digest_line in source
    assert "    if p[2] == 0.0:\n        return _GG0_normal_force(overlap, rate, p[0], p[1])\n" \
           "    return _GG1_normal_force(overlap, rate, p[0], p[1])\n" in source
    assert "    if parameters[0][2] == 0.0:\n        return GB0_SLIDERS(" in source  # after linear_nohistory's two
    assert kernel_source(*kernel_variants(species_config(MIXED_GRAIN_GRAIN)))[1] != digest


def test_numpy_evaluates_each_contact_with_its_species_pairs_law():
    laws = [Hertz(1.47e7), Linear(2.0e4, 0.1), Linear(3.0e4, 0.2), HertzMaterial(2.0e8)]
    bound = PairLaw.of(laws[0], laws)
    assert isinstance(bound, SpeciesPairLaws) and bound.geometry_names() == ("effective_radius",)
    rng = np.random.default_rng(3)
    index = rng.integers(0, 4, 50)
    overlap, rate, radius = rng.uniform(1e-7, 1e-5, 50), rng.normal(size=50), rng.uniform(1e-3, 2e-3, 50)
    force, power = bound.force(overlap, rate, index, {"effective_radius": radius, "effective_mass": None})
    energy = bound.energy(overlap, index, {"effective_radius": radius, "effective_mass": None})
    for k in range(50):
        law = laws[index[k]]
        assert force[k] == law.force(overlap[k], rate[k], radius[k])
        assert energy[k] == law.energy(overlap[k], radius[k])
        assert power[k] == damping_power(force[k], law.force(overlap[k], 0.0, radius[k]), rate[k])


def test_grouped_scatters_each_variants_results_back_in_contact_order():
    groups = np.array([1, 0, 1, 2, 0])
    values = np.arange(5.0)
    result, rows, shared = grouped(groups, lambda k, members: (values[members] * 10 + k, np.full((1, 3), k), 7.0))
    assert result.tolist() == [1.0, 10.0, 21.0, 32.0, 40.0]
    assert rows[:, 0].tolist() == [1, 0, 1, 2, 0] and rows.shape == (5, 3) and shared.tolist() == [7.0] * 5

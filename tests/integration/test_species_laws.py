"""Species pairs of their own law and sub-model types (``granflow.kernels.species_variants``), on
both backends: the closed forms of a head-on impact of two unequal grains whose pair takes an
override of another law type, and numpy/numba agreement of a bidisperse bed whose grain–grain
and grain–base species pairs mix law types, with and without (mixed) sub-models."""
import numpy as np
import pytest

from granflow.contact.base import HERTZ_TIME_FACTOR
from granflow.contact.linear import linear_closed_form
from granflow.kernels.numpy_friction import BoundSliders
from granflow.kernels.numpy_laws import PairLaw, SpeciesPairLaws
from tests.integration.test_friction import TANGENTIAL, frictional_overrides
from granflow.simulation import Simulation
from tests.integration.test_species_bed import SPEED, bidisperse, contact_duration, runs_alike, two_grains

HERTZ = "{type: hertz, stiffness: 2.0e9, reference_velocity: 0.5}"
LINEAR_STIFFNESS, LINEAR_DAMPING = 2.0e6, 1.0
"""The linear law of the impact, N/m and N s/m: t_c ≈ 4.6 µs, e ≈ 0.59 for the unequal pair."""
LINEAR = f"{{type: linear, stiffness: {LINEAR_STIFFNESS}, damping: {LINEAR_DAMPING}, reference_velocity: 0.5}}"


def unequal_impact(load_paper, backend, default, override):
    """The head-on impact of ``two_grains`` with grain_grain ``default`` for every species pair
    but small-large, which takes ``override``: (overlap duration (s), restitution, the run)."""
    simulation = two_grains(load_paper, backend, default, f"contacts.grain_grain.species={{small-large: {override}}}")
    assert isinstance(simulation.forces.grain_grain, SpeciesPairLaws)  # the pair goes through the dispatch
    duration, drift = contact_duration(simulation)
    assert drift < 1e-12
    velocity = simulation.state.velocity[:, 0]
    return duration, (velocity[1] - velocity[0]) / SPEED, simulation


def effective_mass(simulation):
    mass = simulation.state.mass
    return mass.prod() / mass.sum()


def test_an_unequal_pair_of_the_linear_law_among_hertz_pairs_has_its_restitution(load_paper, backend):
    """Once the clipped force is back to zero (t_c) the overlap δ = η|dδ/dt|/k closes at the
    separation speed: the grains overlap for t_c + η/k."""
    duration, restitution, simulation = unequal_impact(load_paper, backend, HERTZ, LINEAR)
    t_c, expected = linear_closed_form(LINEAR_STIFFNESS, LINEAR_DAMPING, effective_mass(simulation))
    assert restitution == pytest.approx(expected, rel=2e-3)
    assert duration == pytest.approx(t_c + LINEAR_DAMPING / LINEAR_STIFFNESS, rel=5e-3)


def test_an_unequal_pair_of_the_hertz_law_among_linear_pairs_has_the_hertz_contact_time(load_paper, backend):
    duration, restitution, simulation = unequal_impact(load_paper, backend, LINEAR, HERTZ)
    expected = HERTZ_TIME_FACTOR * (effective_mass(simulation) ** 2 / (2.0e9**2 * SPEED)) ** 0.2
    assert duration == pytest.approx(expected, rel=5e-3)
    assert restitution == pytest.approx(1.0, rel=1e-3)


def mixed_laws(friction):
    """Overrides of the bidisperse bed: grain_grain Hertz but small-large linear, grain_base
    Kuwabara–Kono but for the large grains Kuwabara–Kono's material form (its R_eff per
    contact), on seed 2031 (its lowest grain is a large one) with the base rising first (phase π)
    into the lowest grains; with
    ``friction`` linear_history and sds rolling on every pair type, but a frictionless
    small-large pair and large grains against the base with linear_nohistory alone."""
    overrides = ["run.seed=2031", "driver.phase=3.141592653589793",
                 "contacts.grain_grain={type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}",
                 "contacts.grain_wall={type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.7, "
                 "reference_velocity: 0.54}",
                 "contacts.grain_base={type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.7, "
                 "reference_velocity: 0.54}"]
    if friction:
        overrides += frictional_overrides()
    base_submodels = f", tangential: {TANGENTIAL['linear_nohistory']}" if friction else ""
    return overrides + [
        "contacts.grain_grain.species={small-large: {type: linear, stiffness: 2.0e5, restitution: 0.6, "
        "reference_velocity: 0.54}}",
        "contacts.grain_base.species={large: {type: kuwabara_kono_material, effective_modulus: 2.0e8, "
        f"restitution: 0.6, reference_velocity: 0.54{base_submodels}}}}}"]


def calls(monkeypatch, cls, name):
    """The ids of the ``cls`` instances whose method ``name`` is called from now on (a set that fills)."""
    called, method = set(), getattr(cls, name)

    def recording(self, *args, **kwargs):
        called.add(id(self))
        return method(self, *args, **kwargs)

    monkeypatch.setattr(cls, name, recording)
    return called


@pytest.mark.parametrize("friction", [False, True])
def test_a_bed_of_mixed_species_laws_runs_alike_on_both_backends(load_paper, monkeypatch, friction):
    laws, sliders = calls(monkeypatch, PairLaw, "force"), calls(monkeypatch, BoundSliders, "__call__")
    reference = runs_alike(load_paper, mixed_laws(friction), friction)
    forces = reference.forces
    base = next(k for k, wall in enumerate(reference.walls) if wall.pair == "grain_base")
    for pair, history in (("grain_grain", "grain_grain"), ("grain_base", f"wall_{base}")):
        assert {id(part) for part in getattr(forces, pair).parts} <= laws, pair  # every variant was evaluated
        if friction:
            assert {id(part) for part in forces.histories[history].parts} <= sliders, pair
    if friction:
        assert reference.losses[0, :3, 1].all() and reference.losses[0, 0, 2] > 0  # friction and rolling acted


def test_the_numba_tables_carry_each_rows_law_and_sub_model_index(load_paper):
    pytest.importorskip("numba")
    laws = Simulation(bidisperse(load_paper, "numba", *mixed_laws(True))).stepper.laws
    assert laws.grain_grain[:, -1].tolist() == [0.0, 1.0, 1.0, 0.0]  # hertz (K, padded), linear (k, η)
    assert laws.grain_grain[0, 1] == 0.0 and laws.grain_base[:, -1].tolist() == [0.0, 1.0]
    tangential, rolling = laws.grain_grain_sliders
    assert tangential[:, -1].tolist() == [0.0, 1.0, 1.0, 0.0] and np.all(rolling[1] == 0.0)

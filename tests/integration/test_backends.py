"""The compiled (numba) backend against the numpy reference: same trajectories, same sums."""
import fractions
import types
import warnings

import attrs
import numpy as np
import pytest

import granflow.registry
from granflow.contact.base import ContactLaw, hertz_contact_time, parameter
from granflow.hookspecs import hookimpl
from granflow.simulation import Simulation

pytest.importorskip("numba")

LAWS = {
    "hertz": "{type: hertz, stiffness: 1.47e7, reference_velocity: 0.54}",
    "kuwabara_kono": "{type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.7, reference_velocity: 0.54}",
    "linear": "{type: linear, stiffness: 2.0e4, restitution: 0.7, reference_velocity: 0.54}",
}
STEPS = 10_000


def bed_on_the_base(load_paper, backend, law, integrator, extra=()):
    """The paper's bed with every pair type on ``law``, its column lowered onto the base and its
    grains fast, so that 10,000 steps see grain–grain, grain–wall and grain–base contacts;
    ``extra`` overrides follow (e.g. sub-models)."""
    overrides = [f"contacts.{pair}={LAWS[law]}" for pair in ("grain_grain", "grain_wall", "grain_base")]
    config = load_paper(*overrides, f"run.backend={backend}", f"integrator={{type: {integrator}}}",
                        "grains.packing=0.35", "grains.initial_speed=2.0", "run.settle=0", *extra)
    simulation = Simulation(config)
    x, r = simulation.state.position, config.grains.species[0].radius
    x[:, 2] -= x[:, 2].min() - r - simulation.driver.stroke / 2  # the base rises into the lowest grains
    return simulation


def advance(simulation, steps):
    s = simulation
    s.start_integrator()
    s.advance(steps)
    return s


@pytest.mark.parametrize("integrator", ["velocity_verlet", "gear"])
@pytest.mark.parametrize("law", sorted(LAWS))
def test_numba_matches_numpy(load_paper, law, integrator):
    runs = {b: advance(bed_on_the_base(load_paper, b, law, integrator), STEPS) for b in ("numpy", "numba")}
    reference, compiled = runs["numpy"], runs["numba"]
    assert compiled.backend == "numba" and reference.backend == "numpy"
    assert reference.dissipated > 0 or law == "hertz"  # contacts happened
    assert reference.base_work != 0.0 and reference.stepper.neighbour_builds > 1
    for name in ("position", "velocity"):
        a, b = getattr(reference.state, name), getattr(compiled.state, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
    assert compiled.base_work == pytest.approx(reference.base_work, rel=1e-9)
    assert compiled.dissipated == pytest.approx(reference.dissipated, rel=1e-9, abs=1e-18)
    assert compiled.stepper.neighbour_builds == reference.stepper.neighbour_builds
    assert compiled.stepper.elastic_energy == pytest.approx(reference.stepper.elastic_energy, rel=1e-6, abs=1e-15)


def test_numba_guard_names_the_contact(load_paper):
    from granflow.errors import NumericalError

    simulation = bed_on_the_base(load_paper, "numba", "kuwabara_kono", "velocity_verlet")
    simulation.dt *= 40
    with pytest.raises(NumericalError, match="radii between grain"):
        advance(simulation, STEPS)


@attrs.frozen
class TabulatedHertz(ContactLaw):
    """A law numba cannot compile: it takes its exponent from a Python Fraction."""

    name = "tabulated_hertz"
    stiffness: float = parameter(doc="N m^-3/2")

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return stiffness * overlap ** float(fractions.Fraction(3, 2))

    @staticmethod
    def elastic_energy(overlap, stiffness):
        return 0.4 * stiffness * overlap**2.5

    def contact_time(self, effective_mass, velocity):
        return hertz_contact_time(self.stiffness, effective_mass, velocity)


def test_uncompilable_law_warns_and_runs_on_numpy(load_paper, monkeypatch):
    plugin = types.SimpleNamespace(granflow_contact_laws=hookimpl(lambda: [TabulatedHertz]))
    registry = granflow.registry.build_registry(extra_plugins=[plugin])
    monkeypatch.setattr(granflow.registry, "get_registry", lambda: registry)
    config = load_paper("contacts.grain_grain={type: tabulated_hertz, stiffness: 1.47e7, reference_velocity: 0.54}",
                        "run.backend=numba")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        simulation = Simulation(config, registry=registry)
    assert simulation.backend == "numpy"
    assert any("tabulated_hertz" in str(w.message) and "numpy" in str(w.message) for w in caught)


def test_auto_backend_prefers_numba(load_paper):
    assert Simulation(load_paper()).backend == "numba"


@pytest.mark.parametrize("integrator", ["velocity_verlet", "gear"])
def test_both_backends_log_the_same_base_episodes(load_paper, integrator):
    logs = {}
    for backend in ("numpy", "numba"):
        simulation = advance(bed_on_the_base(load_paper, backend, "kuwabara_kono", integrator), 4 * STEPS)
        logs[backend] = {**simulation.base_log.drain(), "open": simulation.base_log.open,
                         "touching": simulation.base_log.touching}
    reference, compiled = logs["numpy"], logs["numba"]
    assert len(reference["grain"]) > 3  # grains came and went
    assert np.array_equal(reference["grain"], compiled["grain"])
    for name, values in reference.items():
        assert np.allclose(values, compiled[name], rtol=1e-9, atol=1e-15), name

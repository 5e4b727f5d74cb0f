"""Species beds in the engine, on both backends: the closed-form contact time of a head-on
impact of two unequal grains (K form and material form), energy and momentum of a free elastic
bidisperse bed, and numpy/numba agreement of a bidisperse bed with and without friction."""
import math

import numpy as np
import pytest

from granflow.contact.base import HERTZ_TIME_FACTOR
from granflow.contact.material import effective_modulus
from granflow.simulation import Simulation
from tests.integration.test_friction import frictional_overrides

FREE = ["run.gravity=0", "cell.side_wall=false", "cell.base=false", "run.settle=0", "driver={type: static}",
        "diagnostics=[]"]
"""No gravity, no side wall, no base (and so no diagnostic of the base)."""
PAIR_TYPES = ("grain_grain", "grain_wall", "grain_base")
SPEED = 0.5
"""Approach speed of the head-on impact, m/s."""


def two_grains(load_paper, backend, law, *extra):
    """A small grain (r = 1 mm, ρ = 1100) and a large one (3 mm, ρ = 7800) on the x axis, 1 µm
    apart, approaching head-on at SPEED, on ``law`` (a YAML mapping) for every pair type, then
    the overrides ``extra``; dt is about 1/300 of the contact time."""
    grains = ("[{name: small, count: 1, radius: 1.0e-3, density: 1100.0, young_modulus: 5.0e9, poisson_ratio: 0.3},"
              " {name: large, count: 1, radius: 3.0e-3, density: 7800.0, young_modulus: 2.0e11, poisson_ratio: 0.28}]")
    config = load_paper(f"grains={grains}", f"run.backend={backend}", "run.dt=1.5e-8", "cell.radius=0.02",
                        *FREE, *(f"contacts.{pair}={law}" for pair in PAIR_TYPES), *extra)
    simulation = Simulation(config)
    state = simulation.state
    state.position = [[-1.0005e-3, 0.0, 0.01], [3.0005e-3, 0.0, 0.01]]
    masses = state.mass
    state.velocity = [[SPEED * masses[1] / masses.sum(), 0.0, 0.0], [-SPEED * masses[0] / masses.sum(), 0.0, 0.0]]
    return simulation


def contact_duration(simulation, separation=lambda x: float(np.linalg.norm(x[1] - x[0]))):
    """The time (s) the two grains overlap — between the zero crossings of their gap
    (``separation`` of their positions less their radii), each interpolated linearly between
    steps — stepping one step at a time, and the momentum change relative to the largest |m v|
    of a grain."""
    s = simulation
    s.start_integrator()
    start = s.state.momentum().copy()
    reach = s.state.radius.sum()
    gaps = [separation(s.state.position) - reach]
    while len(gaps) < 20_000 and not (min(gaps) < 0.0 < gaps[-1]):
        s.advance(1)
        gaps.append(separation(s.state.position) - reach)
    assert min(gaps) < 0.0 < gaps[-1], "the grains did not collide and separate"
    gaps = np.array(gaps)
    first, last = np.flatnonzero(gaps < 0.0)[[0, -1]]
    crossing_in = first - 1 + gaps[first - 1] / (gaps[first - 1] - gaps[first])
    crossing_out = last + gaps[last] / (gaps[last] - gaps[last + 1])
    drift = np.abs(s.state.momentum() - start).max() / (s.state.mass * np.abs(s.state.velocity[:, 0])).max()
    return (crossing_out - crossing_in) * s.dt, drift


@pytest.mark.parametrize("form", ["stiffness", "material"])
def test_unequal_grains_collide_for_the_hertz_contact_time(load_paper, backend, form):
    law = ("{type: hertz, stiffness: 2.0e9, reference_velocity: 0.5}" if form == "stiffness"
           else "{type: hertz_material, reference_velocity: 0.5}")
    simulation = two_grains(load_paper, backend, law)
    duration, drift = contact_duration(simulation)
    radius, mass = simulation.state.radius, simulation.state.mass
    r_eff, m_eff = radius.prod() / radius.sum(), mass.prod() / mass.sum()
    stiffness = 2.0e9 if form == "stiffness" else 4.0 / 3.0 * effective_modulus(5.0e9, 0.3, 2.0e11, 0.28) * math.sqrt(r_eff)
    expected = HERTZ_TIME_FACTOR * (m_eff**2 / (stiffness**2 * SPEED)) ** 0.2
    assert duration == pytest.approx(expected, rel=5e-3)
    assert drift < 1e-12


def bidisperse(load_paper, backend, *extra):
    """60 small (r = 1.5 mm) and 8 large (r = 3 mm, denser) grains."""
    grains = ("{species: [{name: small, count: 60, radius: 1.5e-3, density: 1100.0, initial_speed: 2.0},"
              " {name: large, count: 8, radius: 3.0e-3, density: 2500.0, initial_speed: 1.0}], packing: 0.35}")
    return load_paper(f"grains={grains}", f"run.backend={backend}", "cell.radius=0.015", *extra)


def test_a_free_elastic_bidisperse_bed_conserves_energy_and_momentum(load_paper, backend):
    law = "{type: hertz, stiffness: 1.47e7, reference_velocity: 1.0}"
    simulation = Simulation(bidisperse(load_paper, backend, *FREE, *(f"contacts.{pair}={law}" for pair in PAIR_TYPES)))
    s = simulation
    s.start_integrator()
    energy, momentum = sum(s.energies())[0], s.state.momentum().copy()
    s.advance(20_000)
    scale = (s.state.mass[:, None] * np.abs(s.state.velocity)).sum()
    assert s.stepper.neighbour_builds > 1 and s.stepper.elastic_energy.max() >= 0.0
    assert abs(sum(s.energies())[0] - energy) <= 1e-4 * energy
    assert np.abs(s.state.momentum() - momentum).max() <= 1e-12 * scale


def lowered_onto_the_base(simulation):
    """``simulation`` with its bed lowered onto the base's mid-stroke: the base rises into the
    lowest grains."""
    x, r = simulation.state.position, simulation.state.radius
    x[:, 2] -= (x[:, 2] - r).min() - simulation.driver.stroke / 2
    return simulation


def runs_alike(load_paper, extra, rotating):
    """The bidisperse bed with overrides ``extra`` stepped 10,000 times from the base on both
    backends, as ``backends_agree``. Returns the numpy run."""
    return backends_agree(lambda backend: lowered_onto_the_base(Simulation(bidisperse(
        load_paper, backend, "run.settle=0", *extra))), rotating=rotating)


def backends_agree(make, rotating=False, base=True, steps=10_000):
    """``make(backend)``'s Simulation stepped ``steps`` times on both backends: positions,
    velocities (and spins, when ``rotating``), the base's (when it has one) and a moving lid's
    work, the losses and the pair-list builds agree to 1e-9. Returns the numpy run."""
    pytest.importorskip("numba")
    runs = {}
    for backend in ("numpy", "numba"):
        simulation = make(backend)
        simulation.start_integrator()
        simulation.advance(steps)
        runs[backend] = simulation
    reference, compiled = runs["numpy"], runs["numba"]
    assert compiled.backend == "numba" and reference.stepper.neighbour_builds > 1
    assert (reference.dissipated > 0).all() and (reference.base_work != 0.0).all() == base
    names = ("position", "velocity", "angular_velocity") if rotating else ("position", "velocity")
    for name in names:
        a, b = getattr(reference.state, name), getattr(compiled.state, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
    assert compiled.base_work == pytest.approx(reference.base_work, rel=1e-9)
    assert compiled.lid_work == pytest.approx(reference.lid_work, rel=1e-9, abs=1e-18)
    assert compiled.losses == pytest.approx(reference.losses, rel=1e-9, abs=1e-18)
    assert compiled.stepper.neighbour_builds == reference.stepper.neighbour_builds
    return reference


@pytest.mark.parametrize("friction", [False, True])
def test_a_bidisperse_bed_runs_alike_on_both_backends(load_paper, friction):
    law = "{type: kuwabara_kono, stiffness: 1.47e7, restitution: 0.7, reference_velocity: 0.54}"
    extra = [*(f"contacts.{pair}={law}" for pair in PAIR_TYPES),
             "contacts.grain_grain.species={small-large: {type: kuwabara_kono, stiffness: 2.0e7, restitution: 0.5, "
             "reference_velocity: 0.54}}"]
    if friction:  # every species pair of a pair type has its sub-models: the override too
        extra += [*frictional_overrides(), *frictional_overrides(pairs=("grain_grain.species.small-large",))]
    runs_alike(load_paper, extra, friction)

"""Friction and rotation in the engine: invariants, the energy balance, the backends' agreement.

The closed forms of single impacts are in ``test_oblique_impact.py``; here the whole bed.
"""
import fractions
import types
import warnings

import attrs
import numpy as np
import pytest

import granflow.registry
from granflow.contact.base import parameter
from granflow.contact.submodel import TangentialModel
from granflow.hookspecs import hookimpl
from granflow.simulation import Simulation

PAIRS = ("grain_grain", "grain_wall", "grain_base")
TANGENTIAL = {
    "linear_history": "{type: linear_history, stiffness: 1.0e4, damping: 2.0e-3, friction: 0.3}",
    "mindlin_rescale": "{type: mindlin_rescale, shear_modulus: 1.0e8, damping: 2.0e-3, friction: 0.3}",
    "linear_nohistory": "{type: linear_nohistory, damping: 2.0e-2, friction: 0.3}",
}
ROLLING = "{type: sds, stiffness: 2.0e3, damping: 1.0e-4, friction: 0.05}"
STEPS = 10_000


def frictional_overrides(tangential="linear_history", rolling=True, pairs=PAIRS):
    """Overrides giving ``pairs`` the tangential sub-model ``tangential`` (and sds rolling)."""
    overrides = [f"contacts.{pair}.tangential={TANGENTIAL[tangential]}" for pair in pairs]
    return overrides + ([f"contacts.{pair}.rolling={ROLLING}" for pair in pairs] if rolling else [])


def spinning_cluster(load_paper, backend, tangential="linear_history"):
    """Forty frictional grains in free space (no gravity, walls or base), packed in a ball and
    thrown at one another with random velocities and spins: every contact is grain–grain."""
    config = load_paper(*frictional_overrides(tangential), f"run.backend={backend}", "run.gravity=0",
                        "cell.side_wall=false", "cell.base=false", "grains.packing=0.35", "run.settle=0",
                        "driver={type: static}", "diagnostics=[]")
    simulation = Simulation(config)
    state, rng = simulation.state, np.random.default_rng(7)
    centre = state.position.mean(axis=0)
    inward = (centre - state.position) / np.linalg.norm(centre - state.position, axis=1)[:, None]
    state.velocity = rng.normal(scale=0.3, size=state.velocity.shape) + 3.0 * inward  # many collisions
    state.angular_velocity = rng.normal(scale=300.0, size=(state.count, 3))
    return simulation


@pytest.mark.parametrize("tangential", ["linear_history", "mindlin_rescale"])
def test_momentum_and_angular_momentum_are_conserved(load_paper, backend, tangential):
    """Newton's third law for forces and torques: with gravity, walls and base off, the total
    momentum and the angular momentum (orbital plus I ω, about any point) are conserved to
    rounding. (Mindlin runs on numpy only: the compiled kernel is the same code, and compiling
    one more combination of sub-models would cost the suite a minute.)"""
    if backend == "numba" and tangential != "linear_history":
        pytest.skip("one compiled combination of sub-models suffices (see the docstring)")
    simulation = spinning_cluster(load_paper, backend, tangential)
    state = simulation.state
    origin = np.array([0.01, -0.02, 0.03])  # any point
    before = state.momentum(), state.angular_momentum(origin), state.kinetic_energy()
    simulation.start_integrator()
    simulation.advance(STEPS if backend == "numba" else 3_000)
    losses = simulation.losses[0, 0]
    assert losses[1] > 0 and losses[2] > 0, "friction and rolling resistance acted"
    speed = np.linalg.norm(state.velocity, axis=1)
    scale = state.mass @ speed  # the sums' magnitudes: rounding is relative to them
    angular_scale = state.mass @ (np.linalg.norm(state.position - origin, axis=1) * speed) \
        + state.inertia @ np.linalg.norm(state.angular_velocity, axis=1)
    assert np.abs(state.momentum() - before[0]).max() <= 1e-12 * scale
    assert np.abs(state.angular_momentum(origin) - before[1]).max() <= 1e-12 * angular_scale
    assert state.kinetic_energy() < before[2]


def test_energy_balance_closes_with_friction_everywhere(load_paper, tmp_path):
    """100 Hz, linear_history on all three pair types: the base's work equals the dissipation
    (normal, tangential, rolling) plus the energy change (kinetic with rotation, potential,
    elastic with the tangential and rolling springs) to 1e-3 of the work; the split adds up."""
    config = load_paper(*frictional_overrides(), "run.settle=0.1", "run.duration=0.1",
                        "output.interval=0.05", "diagnostics=[]", "output.checkpoint_interval=null")
    summary = Simulation(config).run(output=tmp_path / "friction.nc", progress=False)
    assert abs(summary["energy_balance_residual"]) < 1e-3
    split = [summary[f"dissipated_energy_{pair}_{mechanism}"] for pair in PAIRS
             for mechanism in ("normal", "tangential", "rolling")]
    assert min(split) > 0
    assert sum(split) == pytest.approx(summary["total_dissipated_energy"], rel=1e-9)


@pytest.mark.parametrize("integrator", ["velocity_verlet", "gear"])
def test_frictional_bed_numba_matches_numpy(load_paper, integrator):
    """Positions and angular velocities of the frictional 40-grain bed agree to 1e-9 over
    10,000 steps, with friction and rolling on every pair type."""
    from tests.integration.test_backends import bed_on_the_base

    runs = {}
    for backend in ("numpy", "numba"):
        simulation = bed_on_the_base(load_paper, backend, "kuwabara_kono", integrator,
                                     extra=frictional_overrides())
        simulation.state.angular_velocity = np.random.default_rng(3).normal(scale=100.0, size=(40, 3))
        simulation.start_integrator()
        simulation.advance(STEPS)
        runs[backend] = simulation
    reference, compiled = runs["numpy"], runs["numba"]
    assert compiled.backend == "numba"
    assert (reference.losses[0, :3, 1] > 0).all(), "every pair type of the cell slid (it has no lid)"
    for name in ("position", "velocity", "angular_velocity"):
        a, b = getattr(reference.state, name), getattr(compiled.state, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
    assert compiled.losses == pytest.approx(reference.losses, rel=1e-9, abs=1e-18)
    assert compiled.stepper.elastic_energy == pytest.approx(reference.stepper.elastic_energy, rel=1e-6, abs=1e-15)


@attrs.frozen
class FractionalHistory(TangentialModel):
    """A tangential model numba cannot compile: its stiffness goes through a Python Fraction."""

    name = "fractional_history"
    stiffness: float = parameter(doc="N/m")
    friction: float = parameter(doc="1")

    @staticmethod
    def spring(overlap, effective_radius, effective_mass, stiffness, friction):
        return stiffness * float(fractions.Fraction(1, 1))

    @staticmethod
    def dashpot(overlap, effective_radius, effective_mass, stiffness, friction):
        return 0.0 * overlap


def test_uncompilable_sub_model_warns_and_runs_on_numpy(load_paper, monkeypatch):
    plugin = types.SimpleNamespace(granflow_tangential_models=hookimpl(lambda: [FractionalHistory]))
    registry = granflow.registry.build_registry(extra_plugins=[plugin])
    monkeypatch.setattr(granflow.registry, "get_registry", lambda: registry)
    config = load_paper("contacts.grain_base.tangential={type: fractional_history, stiffness: 1.0e4, friction: 0.3}",
                        "run.backend=numba")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        simulation = Simulation(config, registry=registry)
    assert simulation.backend == "numpy"
    named = [w for w in caught if "fractional_history" in str(w.message) and "numpy" in str(w.message)]
    assert len(named) == 1
    simulation.start_integrator()
    simulation.advance(10)  # and it runs

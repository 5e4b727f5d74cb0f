"""Integrators: measured order of accuracy and energy conservation."""
import math

import numpy as np
import pytest

import granflow
from granflow.integrate import Gear, VelocityVerlet
from tests.conftest import PAPER_MASS, PAPER_STIFFNESS

OMEGA0 = 2 * math.pi  # rad/s


def exact_oscillator(t, zeta):
    """x(t) of x'' = −ω0² x − 2ζ x', x(0) = 1, x'(0) = 0 (underdamped)."""
    omega = math.sqrt(OMEGA0**2 - zeta**2)
    return math.exp(-zeta * t) * (math.cos(omega * t) + zeta / omega * math.sin(omega * t))


def max_error(integrator, dt, zeta, duration=2.0):
    def acceleration(x, v, t):
        return -OMEGA0**2 * x - 2 * zeta * v

    x, v = np.array([1.0]), np.array([0.0])
    integrator.start(x, v, 0.0, dt, acceleration)
    worst = 0.0
    for n in range(round(duration / dt)):
        integrator.step(x, v, n * dt, dt, acceleration)
        worst = max(worst, abs(x[0] - exact_oscillator((n + 1) * dt, zeta)))
    return worst


def measured_order(make, zeta, dt0):
    steps = [dt0 / 2**k for k in range(5)]  # four halvings
    errors = [max_error(make(), dt, zeta) for dt in steps]
    return np.polyfit(np.log(steps), np.log(errors), 1)[0]


@pytest.mark.parametrize("zeta", [0.0, 0.3, 1.0])
@pytest.mark.parametrize("make,dt0", [(VelocityVerlet, 0.02), (Gear, 0.01)])
def test_order_of_accuracy_matches_design(make, dt0, zeta):
    assert measured_order(make, zeta, dt0) == pytest.approx(make.design_order, abs=0.3)


def test_five_value_gear_is_for_position_only_forces():
    assert measured_order(lambda: Gear(values=5), 0.0, 0.01) == pytest.approx(5, abs=0.3)
    assert measured_order(lambda: Gear(values=5), 0.3, 0.01) == pytest.approx(4, abs=0.3)


def test_elastic_hertz_impact_conserves_energy():
    result = granflow.impact("hertz", 0.54, PAPER_MASS, integrator="velocity_verlet", stiffness=PAPER_STIFFNESS)
    assert abs(result.restitution**2 - 1) < 1e-6


def test_gear_history_roundtrip():
    gear = Gear()
    x, v = np.array([1.0]), np.array([0.0])
    acceleration = lambda x, v, t: -x  # noqa: E731
    gear.start(x, v, 0.0, 0.01, acceleration)
    saved = gear.history()
    gear.step(x, v, 0.0, 0.01, acceleration)
    gear.restore(saved)
    assert np.array_equal(gear.history()["scaled_derivatives"], saved["scaled_derivatives"])

"""granflow.analysis.haff: Haff's law and its Enskog ingredients against hand values, limits and
small Monte Carlo checks of the two factors that set the cooling rate (the collision frequency
and the mean energy lost per collision)."""
import math

import numpy as np
import pytest

from granflow.analysis import haff

SIGMA = 2.0e-3  # m
MASS = 1.0471975511965976e-05  # kg: r = 1 mm, 2500 kg/m3
DENSITY = 500 / 0.03**3  # m-3: the granular_gas config
T0 = MASS / 3.0  # J: RMS speed 1 m/s


def maxwellian(rng, temperature, mass, size):
    """``size`` velocities (m/s) of a Maxwellian of temperature ``temperature`` (J)."""
    return rng.normal(scale=math.sqrt(temperature / mass), size=(size, 3))


def test_carnahan_starling_contact_value():
    assert haff.carnahan_starling_contact(0.0) == 1.0
    assert haff.carnahan_starling_contact(0.1) == pytest.approx(0.95 / 0.729, rel=1e-14)
    assert haff.carnahan_starling_contact(0.5) == pytest.approx(6.0, rel=1e-14)
    # low density: g = 1 + (5/2) φ + O(φ²), the exact virial expansion of hard spheres
    phi = 1e-6
    assert (haff.carnahan_starling_contact(phi) - 1.0) / phi == pytest.approx(2.5, rel=1e-5)


def test_solid_fraction_of_the_gas_config():
    assert haff.solid_fraction(DENSITY, SIGMA) == pytest.approx(500 * 4.0 / 3.0 * math.pi * 1e-9 / 0.03**3, rel=1e-14)
    assert haff.solid_fraction(DENSITY, SIGMA) == pytest.approx(0.07757, abs=1e-5)


def test_granular_temperature_is_the_peculiar_kinetic_temperature():
    # two grains of 2 kg at ±1 m/s along x, drifting at (5, 0, 0): Σ m|v − V|² = 4 J, 3 (N − 1) = 3
    velocity = np.array([[6.0, 0.0, 0.0], [4.0, 0.0, 0.0]])
    assert haff.granular_temperature(velocity, np.array([2.0, 2.0])) == pytest.approx(4.0 / 3.0, rel=1e-14)
    rng = np.random.default_rng(1)
    v = maxwellian(rng, T0, MASS, 200_000) + np.array([3.0, -1.0, 2.0])
    assert haff.granular_temperature(v, np.full(len(v), MASS)) == pytest.approx(T0, rel=1e-2)


def test_mean_relative_speed_of_a_maxwellian_by_monte_carlo():
    rng = np.random.default_rng(2)
    relative = maxwellian(rng, T0, MASS, 1_000_000) - maxwellian(rng, T0, MASS, 1_000_000)
    assert np.linalg.norm(relative, axis=1).mean() == pytest.approx(haff.mean_relative_speed(T0, MASS), rel=2e-3)
    assert haff.mean_relative_speed(T0, MASS) == pytest.approx(4.0 / math.sqrt(3.0 * math.pi), rel=1e-14)


def test_dilute_limit_of_the_enskog_frequency_is_the_boltzmann_rate():
    n = 1e3  # m-3: φ = 4e-6
    boltzmann = n * math.pi * SIGMA**2 * haff.mean_relative_speed(T0, MASS)
    assert haff.enskog_collision_frequency(n, SIGMA, T0, MASS) == pytest.approx(boltzmann, rel=2e-5)
    assert haff.enskog_collision_frequency(n, SIGMA, T0, MASS, contact_value=1.0) == pytest.approx(boltzmann, rel=1e-14)


def test_enskog_frequency_hand_value():
    # ω = 4 √π g n σ² √(T/m) at the gas config: g = 1.22467, √(T/m) = 1/√3 m/s
    g = haff.carnahan_starling_contact(haff.solid_fraction(DENSITY, SIGMA))
    assert g == pytest.approx(1.22467, rel=1e-5)
    expected = 4.0 * math.sqrt(math.pi) * g * DENSITY * SIGMA**2 / math.sqrt(3.0)
    assert haff.enskog_collision_frequency(DENSITY, SIGMA, T0, MASS) == pytest.approx(expected, rel=1e-14)
    assert expected == pytest.approx(371.33, rel=1e-4)
    assert haff.mean_free_path(DENSITY, SIGMA) == pytest.approx(
        math.sqrt(8.0 * T0 / (math.pi * MASS)) / expected, rel=1e-12)  # ℓ = ⟨|v|⟩/ω


@pytest.mark.parametrize("restitution", [0.5, 0.9, 0.99])
def test_mean_energy_loss_per_collision_by_monte_carlo(restitution):
    """Collisions sampled by their flux: pairs of Maxwellian velocities, a uniform contact normal,
    weight max(0, g·n̂); each loses (1 − e²)(m/4)(g·n̂)² (equal masses)."""
    rng = np.random.default_rng(3)
    size = 1_000_000
    relative = maxwellian(rng, T0, MASS, size) - maxwellian(rng, T0, MASS, size)
    normal = rng.normal(size=(size, 3))
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    approach = np.maximum(np.einsum("ij,ij->i", relative, normal), 0.0)
    loss = (1.0 - restitution**2) * MASS / 4.0 * approach**2
    mean_loss = (approach * loss).sum() / approach.sum()
    assert mean_loss == pytest.approx(haff.energy_loss_per_collision(T0, restitution), rel=5e-3)
    # and the flux of collisions per unit solid angle integrates to the frequency: ω = g n σ² 4π ⟨max(0, g·n̂)⟩
    n = 1e3
    flux = n * SIGMA**2 * 4.0 * math.pi * approach.mean()
    assert flux == pytest.approx(haff.enskog_collision_frequency(n, SIGMA, T0, MASS, contact_value=1.0), rel=3e-3)


def test_cooling_rate_from_its_parts():
    """ζ T = (collisions per volume and time n ω/2) × (loss per collision) / (heat capacity 3n/2)."""
    e = 0.9
    omega = haff.enskog_collision_frequency(DENSITY, SIGMA, T0, MASS)
    per_volume = DENSITY * omega / 2.0 * haff.energy_loss_per_collision(T0, e) / (1.5 * DENSITY)
    assert haff.cooling_rate(DENSITY, SIGMA, T0, MASS, e) * T0 == pytest.approx(per_volume, rel=1e-14)
    assert 1.0 / haff.haff_time(DENSITY, SIGMA, T0, MASS, e) == pytest.approx((1 - e**2) * omega / 6.0, rel=1e-14)
    assert haff.haff_time(DENSITY, SIGMA, T0, MASS, e) == pytest.approx(0.08504, rel=1e-3)


def test_haff_law_solves_the_cooling_equation():
    from scipy.integrate import solve_ivp

    e = 0.9
    tau = haff.haff_time(DENSITY, SIGMA, T0, MASS, e)
    times = np.linspace(0.0, 5.0 * tau, 11)
    solution = solve_ivp(lambda t, y: -haff.cooling_rate(DENSITY, SIGMA, y, MASS, e) * y, (0.0, times[-1]), [T0],
                         t_eval=times, rtol=1e-11, atol=0.0)
    np.testing.assert_allclose(solution.y[0], haff.haff_temperature(times, T0, tau), rtol=1e-8)
    assert haff.haff_temperature(tau, T0, tau) == pytest.approx(T0 / 4.0, rel=1e-14)
    assert haff.haff_temperature(0.0, T0, tau) == T0
    assert haff.haff_temperature(haff.decade_time(tau), T0, tau) == pytest.approx(T0 / 10.0, rel=1e-13)


def test_critical_length():
    e, n = 0.9, 1e3
    ell = haff.mean_free_path(n, SIGMA)
    dilute = 2.0 * math.pi * ell * math.sqrt(15.0 * math.pi / (16.0 * (1.0 - e**2)))
    assert haff.critical_length(n, SIGMA, MASS, e) == pytest.approx(dilute, rel=1e-4)
    assert dilute == pytest.approx(10.78 * ell / math.sqrt(1.0 - e**2), rel=1e-3)
    # ∝ 1/√(1 − e²), and independent of the mass (both ζ and ν scale as √(T/m))
    ratio = haff.critical_length(DENSITY, SIGMA, MASS, 0.99) / haff.critical_length(DENSITY, SIGMA, MASS, 0.9)
    assert ratio == pytest.approx(math.sqrt(0.19 / (1 - 0.99**2)), rel=1e-12)
    assert haff.critical_length(DENSITY, SIGMA, 7.0 * MASS, e) == pytest.approx(
        haff.critical_length(DENSITY, SIGMA, MASS, e), rel=1e-12)
    # the gas config: the 30 mm box is well inside
    assert haff.critical_length(DENSITY, SIGMA, MASS, e) == pytest.approx(0.0730, rel=1e-3)


def test_enskog_viscosity_dilute_limit():
    dilute = 5.0 / (16.0 * SIGMA**2) * math.sqrt(MASS * T0 / math.pi)
    assert haff.enskog_shear_viscosity(1e3, SIGMA, T0, MASS) == pytest.approx(dilute, rel=1e-5)
    assert haff.enskog_shear_viscosity(DENSITY, SIGMA, T0, MASS) > dilute


def test_sonine_coefficient():
    assert haff.sonine_a2(1.0) == 0.0
    assert haff.sonine_a2(1.0 / math.sqrt(2.0)) == pytest.approx(0.0, abs=1e-15)
    assert haff.sonine_a2(0.9) == pytest.approx(16 * 0.1 * (1 - 1.62) / (81 - 15.3 + 30 * 0.81 * 0.1), rel=1e-14)
    assert 3.0 * haff.sonine_a2(0.9) / 16.0 == pytest.approx(-0.00273, abs=1e-5)

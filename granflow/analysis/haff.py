"""Haff's law: the homogeneous cooling of a gas of smooth inelastic hard spheres (kinetic theory).

A gas of N smooth spheres of diameter σ (m) and mass m (kg) at number density n (m⁻³), solid
fraction φ = n π σ³ / 6, colliding with a constant normal restitution e, stays homogeneous (in a
box smaller than the critical length below) and cools by Haff's law
(P. K. Haff, "Grain flow as a fluid-mechanical phenomenon", J. Fluid Mech. 134, 401 (1983);
N. V. Brilliantov & T. Pöschel, *Kinetic Theory of Granular Gases*, Oxford University Press
(2004), the homogeneous cooling state)::

    dT/dt = −ζ T,    ζ = (1 − e²) ω(T) / 3,
    ω(T) = 4 √π g(φ) n σ² √(T/m)                         (Enskog collision frequency per particle)
    T(t) = T₀ / (1 + t/τ)²,    1/τ = (1 − e²) ω(T₀) / 6

with g(φ) = (1 − φ/2)/(1 − φ)³ the Carnahan–Starling pair correlation at contact. This is
ζ = (4√π/3)(1 − e²) g n σ² √(T/m), the Enskog cooling rate of Brilliantov & Pöschel (2004)
and of Garzó & Dufty (Phys. Rev. E 59, 5895 (1999): ζ = (2√(2π)/3)(1 − e²) g n σ² √(2T/m)
without its Sonine correction, the same).

**Temperature.** T is the granular temperature in energy units (J), the kinetic temperature
T = ⟨m |v − ⟨v⟩|²⟩ / 3 (k_B = 1: it is (2/3) of the mean peculiar kinetic energy per grain);
``granular_temperature`` measures it from velocities. T/m (m² s⁻²) is the variance of one
velocity component.

**Derivation** (every factor, since each is easy to get wrong by 2):

* Collision frequency. Relative to a given sphere, the others arrive on its collision sphere of
  radius σ (area π σ² seen along the relative velocity g) at density g(φ) n (Enskog: the density
  at contact is raised by the pair correlation g(φ)), so one particle collides ω = g n π σ² ⟨|g|⟩
  times per second. For Maxwellian velocities of variance T/m per component, g = v₁ − v₂ is
  Maxwellian of variance 2T/m, and ⟨|g|⟩ = √2 ⟨|v|⟩ = √2 √(8T/(π m)) = 4 √(T/(π m)); hence
  ω = 4 √π g n σ² √(T/m). That is per particle: the collisions per unit volume and time are
  n ω / 2 (each involves two particles). For g = 1 it is the dilute Boltzmann rate.
* Energy lost per collision. Equal masses, reduced mass m/2, normal relative velocity
  g_n = g·n̂: the collision takes (1 − e²)(m/4) g_n² of kinetic energy. Collisions happen at a
  rate ∝ g_n (flux), so over colliding pairs ⟨g_n²⟩ = ∫ g_n³ e^{−g_n²/(4T/m)} / ∫ g_n e^{…}
  = 4T/m (g_n > 0), and the mean loss per collision is (1 − e²) T.
* Cooling. The energy density (3/2) n T changes at −(n ω/2) (1 − e²) T, so
  dT/dt = −(1 − e²) ω T / 3. With ω ∝ √T, T(t) = T₀/(1 + t/τ)² solves it when
  2/τ = (1 − e²) ω(T₀)/3, i.e. 1/τ = (1 − e²) ω(T₀)/6.

**Neglected.** (i) The velocity distribution of the homogeneous cooling state is not exactly
Maxwellian: its second Sonine coefficient a₂ (``sonine_a2``, van Noije & Ernst, Granular Matter
1, 57 (1998)) multiplies ζ by 1 + 3a₂/16, i.e. by 0.9973 at e = 0.9. (ii) Velocity correlations
beyond molecular chaos (ring collisions), small at e ≥ 0.9. (iii) For soft spheres, the finite
contact duration t_c and the overlap (of order ω t_c, δ/σ).

**Critical length.** The homogeneous state is linearly unstable to the shearing (vortex) mode
of wavenumber k when ν k² < ζ/2 (the transverse velocity decays by viscosity at ν k² while the
thermal speed √(T/m) decays at ζ/2; Goldhirsch & Zanetti, PRL 70, 1619 (1993); McNamara,
Phys. Fluids A 5, 3056 (1993); Brilliantov & Pöschel (2004); Garzó, PRE 72, 021106
(2005)): k_c = √(ζ / (2ν)), ν = η/(n m) the kinematic viscosity. A periodic box of side L
holds wavenumbers 2π/L and up, so it stays homogeneous (no vortices, then no clusters: the
clustering, heat-mode instability sets in at longer wavelengths still) while
L < L_c = 2π/k_c = 2π √(2ν/ζ). In the dilute limit with the Chapman–Enskog viscosity
η₀ = (5/(16 σ²)) √(m T/π) this is L_c = 2π ℓ √(15π / (16 (1 − e²))) ≈ 10.8 ℓ/√(1 − e²), ℓ the
mean free path; ``critical_length`` uses the elastic Enskog viscosity at φ (the inelastic
corrections raise η by a few per cent at e = 0.9, so L_c is slightly underestimated: the
criterion is conservative). T cancels: L_c depends on n, σ and e only.
"""
import math

import numpy as np

SQRT_PI = math.sqrt(math.pi)


def carnahan_starling_contact(solid_fraction):
    """The Carnahan–Starling pair correlation of hard spheres at contact,
    g(φ) = (1 − φ/2)/(1 − φ)³ (dimensionless; g(0) = 1) at solid fraction φ (N. F. Carnahan &
    K. E. Starling, J. Chem. Phys. 51, 635 (1969))."""
    phi = np.asarray(solid_fraction, dtype=float)
    return (1.0 - 0.5 * phi) / (1.0 - phi) ** 3


def solid_fraction(number_density, diameter):
    """φ = n π σ³/6 (dimensionless) for spheres of diameter ``diameter`` σ (m) at
    ``number_density`` n (m⁻³)."""
    return number_density * math.pi * diameter**3 / 6.0


def granular_temperature(velocity, mass):
    """The kinetic (granular) temperature T in J of grains of velocities ``velocity`` (N, 3)
    (m/s) and masses ``mass`` (N,) (kg): T = Σ m |v − V|² / (3 (N − 1)), V the mass-weighted
    mean velocity. The N − 1 counts the degrees of freedom left in the centre-of-mass frame, so
    that ⟨|v_i − v_j|²⟩ over pairs is 6T/m for equal masses, as for independent grains (the
    relative velocities are what set the collision rate); it differs from the plain mean
    ⟨m |v − V|²⟩/3 by a factor N/(N − 1)."""
    velocity, mass = np.asarray(velocity, dtype=float), np.asarray(mass, dtype=float)
    peculiar = velocity - (mass[:, None] * velocity).sum(axis=0) / mass.sum()
    return float((mass * np.einsum("ij,ij->i", peculiar, peculiar)).sum() / (3.0 * (len(mass) - 1)))


def mean_relative_speed(temperature, mass):
    """⟨|v₁ − v₂|⟩ = 4 √(T/(π m)) (m/s) of two grains of mass ``mass`` (kg) drawn from the
    Maxwellian of temperature ``temperature`` (J)."""
    return 4.0 * np.sqrt(temperature / (math.pi * mass))


def enskog_collision_frequency(number_density, diameter, temperature, mass, contact_value=None):
    """The Enskog collision frequency per particle, ω = 4 √π g n σ² √(T/m) (s⁻¹), of hard
    spheres of diameter σ (m) and mass m (kg) at number density n (m⁻³) and granular
    temperature T (J). ``contact_value`` g defaults to the Carnahan–Starling value at
    φ = n π σ³/6; g = 1 gives the dilute Boltzmann rate n π σ² ⟨|v₁ − v₂|⟩. Collisions per unit
    volume and time are n ω / 2."""
    g = carnahan_starling_contact(solid_fraction(number_density, diameter)) if contact_value is None \
        else contact_value
    return 4.0 * SQRT_PI * g * number_density * diameter**2 * np.sqrt(temperature / mass)


def energy_loss_per_collision(temperature, restitution):
    """The mean kinetic energy (J) one collision of restitution e takes from a Maxwellian gas of
    temperature T (J): (1 − e²) T (equal masses)."""
    return (1.0 - restitution**2) * temperature


def cooling_rate(number_density, diameter, temperature, mass, restitution):
    """ζ = (1 − e²) ω(T)/3 (s⁻¹), so that dT/dt = −ζ T (Haff; Enskog ω)."""
    return (1.0 - restitution**2) * enskog_collision_frequency(number_density, diameter, temperature, mass) / 3.0


def haff_time(number_density, diameter, temperature, mass, restitution):
    """Haff's cooling time τ = 6 / ((1 − e²) ω(T₀)) (s) at the initial temperature
    ``temperature`` T₀ (J): T(t) = T₀/(1 + t/τ)²."""
    return 6.0 / ((1.0 - restitution**2)
                  * enskog_collision_frequency(number_density, diameter, temperature, mass))


def haff_temperature(time, initial_temperature, cooling_time):
    """Haff's law T(t) = T₀ / (1 + t/τ)² (units of T₀) at ``time`` t (s) for the cooling time
    τ (s)."""
    return initial_temperature / (1.0 + np.asarray(time, dtype=float) / cooling_time) ** 2


def decade_time(cooling_time):
    """The time (s) Haff's law takes to cool by a decade, T₀ → T₀/10: (√10 − 1) τ."""
    return (math.sqrt(10.0) - 1.0) * cooling_time


def mean_free_path(number_density, diameter):
    """The Enskog mean free path ℓ = ⟨|v|⟩/ω = 1/(√2 π g n σ²) (m), g the Carnahan–Starling value."""
    g = carnahan_starling_contact(solid_fraction(number_density, diameter))
    return 1.0 / (math.sqrt(2.0) * math.pi * g * number_density * diameter**2)


def enskog_shear_viscosity(number_density, diameter, temperature, mass):
    """The Enskog shear viscosity of elastic hard spheres (Pa s), first Sonine approximation
    (Chapman & Cowling, *The Mathematical Theory of Non-uniform Gases*, 3rd ed. (1970), dense gases):
    η = η₀ [(1 + 8φg/5)²/g + (768/(25π)) φ² g], η₀ = (5/(16 σ²)) √(m T/π)."""
    phi = solid_fraction(number_density, diameter)
    g = carnahan_starling_contact(phi)
    dilute = 5.0 / (16.0 * diameter**2) * np.sqrt(mass * temperature / math.pi)
    return dilute * ((1.0 + 1.6 * phi * g) ** 2 / g + 768.0 / (25.0 * math.pi) * phi**2 * g)


def critical_length(number_density, diameter, mass, restitution):
    """The side L_c = 2π √(2ν/ζ) (m) above which a periodic box of the gas is unstable to the
    shearing mode (then clusters): ν = η/(n m) the kinematic Enskog viscosity, ζ the cooling
    rate (both ∝ √T, so T drops out). A box with every side below it stays homogeneous."""
    temperature = 1.0  # J: cancels
    nu = enskog_shear_viscosity(number_density, diameter, temperature, mass) / (number_density * mass)
    zeta = cooling_rate(number_density, diameter, temperature, mass, restitution)
    return 2.0 * math.pi * math.sqrt(2.0 * nu / zeta)


def sonine_a2(restitution):
    """The second Sonine coefficient a₂ of the homogeneous cooling state in 3D (van Noije &
    Ernst 1998): a₂ = 16 (1 − e)(1 − 2e²) / (81 − 17 e + 30 e² (1 − e)); the cooling rate is
    ζ (1 + 3 a₂/16) with it (−0.27 % at e = 0.9, neglected by Haff's law here)."""
    e = restitution
    return 16.0 * (1.0 - e) * (1.0 - 2.0 * e**2) / (81.0 - 17.0 * e + 30.0 * e**2 * (1.0 - e))

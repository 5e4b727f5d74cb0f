"""Material forms of Hertz and Kuwabara–Kono: the stiffness from the contact's size and its
materials, K = (4/3) E* √R_eff, so one law serves every pair of grain sizes.

``hertz_material``: F = (4/3) E* √R_eff δ^{3/2}. ``kuwabara_kono_material`` (Brilliantov et al.
1996): F = (4/3) E* √R_eff (δ^{3/2} + (3/2) A δ^{1/2} dδ/dt), clipped at zero, A the dissipation
time. At a given R_eff each is the paper's K form (``granflow.contact.hertz``,
``granflow.contact.kuwabara_kono``) with K = (4/3) E* √R_eff and γ = (3/2) A K (``k_form``), so
the elastic Hertz contact time and the Müller–Pöschel Padé restitution apply with those values.
E* mixes the two bodies' Young's moduli E and Poisson ratios ν (``effective_modulus``).
"""
import attrs
import numpy as np

from granflow.config.fields import parse_number
from granflow.contact.base import ContactLaw, nonnegative_finite, parameter
from granflow.contact.hertz import Hertz
from granflow.contact.kuwabara_kono import KuwabaraKono, pade_restitution
from granflow.errors import ConfigError


def hertz_stiffness(effective_modulus, effective_radius):
    """K = (4/3) E* √R_eff in N m^-3/2 (E* in Pa, R_eff in m)."""
    return 4.0 / 3.0 * effective_modulus * np.sqrt(effective_radius)


@attrs.frozen
class HertzMaterial(ContactLaw):
    """Elastic Hertz normal force of two elastic spheres; E* in Pa, R_eff in m."""

    name = "hertz_material"
    effective_modulus: float = parameter(doc="effective Young's modulus E*, Pa")

    @staticmethod
    def normal_force(overlap, overlap_rate, effective_radius, effective_modulus):
        stiffness = 4.0 / 3.0 * effective_modulus * np.sqrt(effective_radius)
        return np.maximum(stiffness * overlap * np.sqrt(overlap), 0.0)

    @staticmethod
    def elastic_energy(overlap, effective_radius, effective_modulus):
        return 8.0 / 15.0 * effective_modulus * np.sqrt(effective_radius) * overlap * overlap * np.sqrt(overlap)

    def k_form(self, effective_radius):
        """The ``hertz`` law of this contact at R_eff (m): K = (4/3) E* √R_eff."""
        return Hertz(float(hertz_stiffness(self.effective_modulus, effective_radius)))

    def contact_time(self, effective_mass, velocity, effective_radius):
        """The elastic Hertz contact time in s (m_eff in kg, v in m/s, R_eff in m)."""
        return self.k_form(effective_radius).contact_time(effective_mass, velocity)


@attrs.frozen
class KuwabaraKonoMaterial(ContactLaw):
    """Viscoelastic Hertz normal force of two spheres (Brilliantov et al. 1996); E* in Pa, A in s."""

    name = "kuwabara_kono_material"
    damping_parameter = "dissipation_time"
    effective_modulus: float = parameter(doc="effective Young's modulus E*, Pa")
    dissipation_time: float = parameter(validator=nonnegative_finite, doc="dissipation time A, s")

    @staticmethod
    def normal_force(overlap, overlap_rate, effective_radius, effective_modulus, dissipation_time):
        stiffness = 4.0 / 3.0 * effective_modulus * np.sqrt(effective_radius)
        root = np.sqrt(overlap)
        return np.maximum(stiffness * root * (overlap + 1.5 * dissipation_time * overlap_rate), 0.0)

    @staticmethod
    def elastic_energy(overlap, effective_radius, effective_modulus, dissipation_time):
        return 8.0 / 15.0 * effective_modulus * np.sqrt(effective_radius) * overlap * overlap * np.sqrt(overlap)

    def k_form(self, effective_radius):
        """The ``kuwabara_kono`` law of this contact at R_eff (m): K = (4/3) E* √R_eff,
        γ = (3/2) A K."""
        stiffness = float(hertz_stiffness(self.effective_modulus, effective_radius))
        return KuwabaraKono(stiffness, 1.5 * self.dissipation_time * stiffness)

    def contact_time(self, effective_mass, velocity, effective_radius):
        """The elastic Hertz contact time in s (m_eff in kg, v in m/s, R_eff in m)."""
        return self.k_form(effective_radius).contact_time(effective_mass, velocity)

    def pade_restitution(self, velocity, effective_mass, effective_radius):
        """The Müller–Pöschel Padé restitution at ``velocity`` (m/s) for m_eff (kg), R_eff (m)."""
        equivalent = self.k_form(effective_radius)
        return pade_restitution(velocity, equivalent.damping, equivalent.stiffness, effective_mass)


MATERIAL_CONTACT_LAWS = (HertzMaterial, KuwabaraKonoMaterial)
"""The built-in laws written per unit size (they declare ``effective_radius``)."""


def effective_modulus(young_modulus, poisson_ratio, other_young_modulus=None, other_poisson_ratio=None):
    """E* = ((1 − ν₁²)/E₁ + (1 − ν₂²)/E₂)⁻¹ in Pa of two bodies (E in Pa, −1 < ν < 0.5); the
    other body rigid when its values are omitted (E* = E₁/(1 − ν₁²)). A ConfigError naming the
    value that is out of range, or the other body's value missing when only one is given."""
    compliance = _compliance(young_modulus, poisson_ratio, "young_modulus", "poisson_ratio")
    if other_young_modulus is not None or other_poisson_ratio is not None:
        for name, value in (("other_young_modulus", other_young_modulus), ("other_poisson_ratio", other_poisson_ratio)):
            if value is None:
                raise ConfigError(name, "missing (give both of the other body's values, or neither for a rigid one)")
        compliance += _compliance(other_young_modulus, other_poisson_ratio, "other_young_modulus",
                                  "other_poisson_ratio")
    return 1.0 / compliance


def _compliance(young_modulus, poisson_ratio, young_name, poisson_name):
    """(1 − ν²)/E in 1/Pa of one body, its values checked (ConfigError naming the value)."""
    young_modulus = parse_number(young_modulus, young_name, minimum=0, exclusive_minimum=True)
    poisson_ratio = parse_number(poisson_ratio, poisson_name, minimum=-1, maximum=0.5, exclusive_minimum=True,
                                 exclusive_maximum=True)
    return (1.0 - poisson_ratio * poisson_ratio) / young_modulus

"""Kuwabara–Kono (viscoelastic Hertz) contact: F = K δ^{3/2} + γ δ^{1/2} dδ/dt, clipped at 0.

Brilliantov et al. (1996) derive the same form. With the force clipped at zero the contact ends
when the force (not the overlap) returns to zero; the restitution coefficient then follows the
Müller & Pöschel (2011) Padé form in x = β^{1/2} v^{1/10}, β = (γ/K)(K/m_eff)^{2/5}.
"""
import attrs
import numpy as np

from granflow.contact.base import ContactLaw, hertz_contact_time, nonnegative_finite, parameter


@attrs.frozen
class KuwabaraKono(ContactLaw):
    """Viscoelastic Hertz normal force; K in N m^-3/2, γ in N s m^-3/2."""

    name = "kuwabara_kono"
    damping_parameter = "damping"
    stiffness: float = parameter(doc="Hertz stiffness K, N m^-3/2")
    damping: float = parameter(validator=nonnegative_finite, doc="damping γ, N s m^-3/2")

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness, damping):
        root = np.sqrt(overlap)
        return np.maximum(root * (stiffness * overlap + damping * overlap_rate), 0.0)

    @staticmethod
    def elastic_energy(overlap, stiffness, damping):
        return 0.4 * stiffness * overlap * overlap * np.sqrt(overlap)

    def contact_time(self, effective_mass, velocity):
        return hertz_contact_time(self.stiffness, effective_mass, velocity)


PADE_COEFFICIENTS = (0.501086, 1.15345, 0.577977, 0.532178)
"""Müller & Pöschel (2011) Padé coefficients of e(x), x = β^{1/2} v^{1/10}."""


def dimensionless_damping(damping, stiffness, effective_mass):
    """β = (γ/K)(K/m_eff)^{2/5}, in s^{1/5} m^{-1/5} (so that β v^{1/5} is dimensionless)."""
    return damping / stiffness * (stiffness / effective_mass) ** 0.4


def pade_restitution(velocity, damping, stiffness, effective_mass):
    """Müller–Pöschel Padé approximation of the viscoelastic-Hertz restitution coefficient."""
    x = np.sqrt(dimensionless_damping(damping, stiffness, effective_mass)) * velocity**0.1
    c1, c2, c3, c4 = PADE_COEFFICIENTS
    return (1 + c1 * x) / (1 + c1 * x + c2 * x**2 + c3 * x**3 + c4 * x**4)

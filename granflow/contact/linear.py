"""Linear spring–dashpot contact: F = k δ + η dδ/dt, clipped at 0 (no attraction).

Closed forms (Schwager & Pöschel 2007) for the clipped force, with ω0² = k/m_eff,
ζ = η/(2 m_eff), ω = √(ω0² − ζ²): the force returns to zero at
t_c = (π − atan2(2ζω, ω0² − 2ζ²)) / ω, and e = e^{−ζ t_c} |cos ωt_c − (ζ/ω) sin ωt_c|.
Ending at δ = 0 instead would give t_c = π/ω and e = e^{−ζπ/ω}; clipping selects the former.
"""
import math

import attrs
import numpy as np

from granflow.contact.base import ContactLaw, nonnegative_finite, parameter


@attrs.frozen
class Linear(ContactLaw):
    """Linear spring–dashpot normal force; k in N/m, η in N s/m."""

    name = "linear"
    damping_parameter = "damping"
    stiffness: float = parameter(doc="spring constant k, N/m")
    damping: float = parameter(validator=nonnegative_finite, doc="dashpot coefficient η, N s/m")

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness, damping):
        return np.maximum(stiffness * overlap + damping * overlap_rate, 0.0)

    @staticmethod
    def elastic_energy(overlap, stiffness, damping):
        return 0.5 * stiffness * overlap * overlap

    def contact_time(self, effective_mass, velocity):
        return math.pi * math.sqrt(effective_mass / self.stiffness)


def linear_closed_form(stiffness, damping, effective_mass):
    """(contact time in s, restitution) of the clipped linear spring–dashpot, underdamped case."""
    omega0_sq = stiffness / effective_mass
    zeta = damping / (2.0 * effective_mass)
    omega = math.sqrt(omega0_sq - zeta**2)
    t_c = (math.pi - math.atan2(2.0 * zeta * omega, omega0_sq - 2.0 * zeta**2)) / omega
    restitution = math.exp(-zeta * t_c) * abs(math.cos(omega * t_c) - zeta / omega * math.sin(omega * t_c))
    return t_c, restitution

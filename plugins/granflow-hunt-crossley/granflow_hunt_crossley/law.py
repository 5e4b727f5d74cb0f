"""Hunt–Crossley contact: F = K δ^{3/2} (1 + (3/2) α dδ/dt), clipped at zero.

K. H. Hunt and F. R. E. Crossley, "Coefficient of restitution interpreted as damping in
vibroimpact", J. Appl. Mech. 42(2), 440–445 (1975). The damping force (3/2) α K δ^{3/2} dδ/dt
vanishes with the overlap, so the force is continuous at first touch and at separation.

Restitution. With w = dδ/dt and c = (3/2) α, m_eff δ'' = −F is separable:
m_eff w dw / (1 + c w) = −K δ^{3/2} dδ. Over a whole contact δ goes from 0 back to 0, so the right
side integrates to zero and the restitution e = −w_out/v depends on x = c v alone:

    x − ln(1 + x) = −e x − ln(1 − e x)                               (exact)

The force stays positive in a binary impact (as dδ/dt falls towards −1/c the force vanishes, so
e x < 1 and the clip never acts); it acts only for separation rates imposed from outside. Series:
e = 1 − α v + (α v)² + O((α v)³), the first-order term being Hunt & Crossley's α = (1 − e)/v
(the constant 1 of e ≈ 1 − α v is verified numerically in the tests: (1 − e)/(α v) from
``granflow.impact`` equals 1 − α v to 2 (α v)² + 1e-4 for α v = 0.001–0.01); for large damping
e → 2/(3 α v). ``restitution`` solves the exact relation; the tests check it against
``granflow.impact`` for α v = 0.05–3 and several stiffnesses and masses, to 3e-4.
"""
import math

import attrs
import numpy as np

from granflow.contact.base import ContactLaw, hertz_contact_time, nonnegative_finite, parameter


@attrs.frozen
class HuntCrossley(ContactLaw):
    """Hunt–Crossley normal force; K in N m^-3/2, α in s/m."""

    name = "hunt_crossley"
    damping_parameter = "alpha"
    stiffness: float = parameter(doc="Hertz stiffness K, N m^-3/2")
    alpha: float = parameter(validator=nonnegative_finite, doc="Hunt-Crossley damping alpha, s/m")

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness, alpha):
        return np.maximum(stiffness * overlap * np.sqrt(overlap) * (1.0 + 1.5 * alpha * overlap_rate), 0.0)

    @staticmethod
    def elastic_energy(overlap, stiffness, alpha):
        return 0.4 * stiffness * overlap * overlap * np.sqrt(overlap)

    def contact_time(self, effective_mass, velocity):
        """The elastic Hertz contact time, s (damping lengthens it: by 5 % at e = 0.71)."""
        return hertz_contact_time(self.stiffness, effective_mass, velocity)


def restitution(alpha, velocity):
    """Exact restitution of a binary Hunt–Crossley impact, α in s/m, impact speed in m/s
    (independent of the stiffness and of the mass)."""
    from scipy.optimize import brentq  # imported here: scipy.optimize takes ~0.5 s to import

    x = 1.5 * alpha * velocity
    if x == 0.0:
        return 1.0
    # in s = −ln(1 − e x) the relation reads s − 1 + e^{−s} = x − ln(1 + x), increasing in s and
    # solvable where e x is within rounding of 1 (large damping)
    right = x - math.log1p(x)
    s = brentq(lambda s: s + math.expm1(-s) - right, 0.0, right + 1.0, xtol=1e-300, rtol=4 * np.finfo(float).eps)
    return -math.expm1(-s) / x

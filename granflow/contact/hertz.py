"""Elastic Hertz contact: F = K δ^{3/2}."""
import attrs
import numpy as np

from granflow.contact.base import ContactLaw, hertz_contact_time, parameter


@attrs.frozen
class Hertz(ContactLaw):
    """Elastic Hertz normal force; ``stiffness`` K in N m^-3/2."""

    name = "hertz"
    stiffness: float = parameter(doc="Hertz stiffness K, N m^-3/2")

    @staticmethod
    def normal_force(overlap, overlap_rate, stiffness):
        return np.maximum(stiffness * overlap * np.sqrt(overlap), 0.0)

    @staticmethod
    def elastic_energy(overlap, stiffness):
        return 0.4 * stiffness * overlap * overlap * np.sqrt(overlap)

    def contact_time(self, effective_mass, velocity):
        return hertz_contact_time(self.stiffness, effective_mass, velocity)

"""ParticleState: the one owner of the per-grain arrays of a run."""
import attrs
import numpy as np


@attrs.define(eq=False)
class ParticleState:
    """Positions (m) and velocities (m/s), shape (N, 3); radii (m) and masses (kg), shape (N,);
    the time ``t`` in s. Arrays are updated in place by the integrator."""

    position: np.ndarray
    velocity: np.ndarray
    radius: np.ndarray
    mass: np.ndarray
    t: float = 0.0

    @property
    def count(self):
        return len(self.radius)

    def kinetic_energy(self):
        """Σ ½ m v², J."""
        return float(0.5 * np.dot(self.mass, np.einsum("ij,ij->i", self.velocity, self.velocity)))

    def momentum(self):
        """Σ m v, kg m/s, shape (3,)."""
        return self.mass @ self.velocity

    def potential_energy(self, gravity):
        """Σ m g z, J (z = 0 at the base's lowest position)."""
        return float(gravity * np.dot(self.mass, self.position[:, 2]))

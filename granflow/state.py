"""ParticleState: the one owner of the per-grain arrays of a run."""
import attrs
import numpy as np


def _in_place(instance, attribute, value):
    """Assigning a state array writes into the array the integrator advances (the state keeps
    its memory, so a user may set ``state.angular_velocity = ...`` before ``run()``)."""
    current = getattr(instance, attribute.name)
    current[...] = value
    return current


@attrs.define(eq=False)
class ParticleState:
    """Positions (m), velocities (m/s) and angular velocities (rad/s), shape (N, 3); radii (m),
    masses (kg), moments of inertia (kg m²) and species indices (into ``config.grains.species``;
    all 0 by default), shape (N,); the time ``t`` in s. The arrays are
    updated in place by the integrator; assigning one writes into it.

    Grains rotate when ``inertia`` is given. The integrator then advances ``coordinates`` =
    [position; rotation] and ``rates`` = [velocity; angular_velocity], shape (2N, 3), whose
    halves these arrays are: ``rotation`` is ∫ω dt (rad), the integrated angular velocity
    (not an orientation: finite rotations do not add as vectors). Without ``inertia``,
    ``coordinates`` and ``rates`` are ``position`` and ``velocity`` and ``angular_velocity`` is zero.
    """

    position: np.ndarray = attrs.field(on_setattr=_in_place)
    velocity: np.ndarray = attrs.field(on_setattr=_in_place)
    radius: np.ndarray
    mass: np.ndarray
    t: float = 0.0
    angular_velocity: np.ndarray = attrs.field(default=None, on_setattr=_in_place)
    inertia: np.ndarray = None
    species: np.ndarray = None
    coordinates: np.ndarray = attrs.field(init=False, on_setattr=attrs.setters.frozen)
    rates: np.ndarray = attrs.field(init=False, on_setattr=attrs.setters.frozen)

    def __attrs_post_init__(self):
        n = len(self.radius)
        spin = np.zeros((n, 3)) if self.angular_velocity is None else np.asarray(self.angular_velocity, dtype=float)
        if self.inertia is None:
            coordinates, rates = self.position, self.velocity
        else:
            coordinates = np.concatenate([self.position, np.zeros((n, 3))])
            rates = np.concatenate([self.velocity, spin])
            object.__setattr__(self, "position", coordinates[:n])
            object.__setattr__(self, "velocity", rates[:n])
            spin = rates[n:]
        object.__setattr__(self, "angular_velocity", spin)
        if self.species is None:
            self.species = np.zeros(n, dtype=np.intp)
        object.__setattr__(self, "coordinates", coordinates)
        object.__setattr__(self, "rates", rates)

    @property
    def count(self):
        return len(self.radius)

    @property
    def rotating(self):
        """Whether the grains rotate (the run has tangential or rolling contact sub-models)."""
        return self.inertia is not None

    @property
    def rotation(self):
        """∫ω dt (rad), shape (N, 3): zero unless the grains rotate."""
        return self.coordinates[self.count:] if self.rotating else np.zeros((self.count, 3))

    def kinetic_energy(self):
        """Σ ½ m v² + ½ I ω², J."""
        energy = 0.5 * np.dot(self.mass, np.einsum("ij,ij->i", self.velocity, self.velocity))
        if self.rotating:
            energy += 0.5 * np.dot(self.inertia, np.einsum("ij,ij->i", self.angular_velocity, self.angular_velocity))
        return float(energy)

    def momentum(self):
        """Σ m v, kg m/s, shape (3,)."""
        return self.mass @ self.velocity

    def angular_momentum(self, origin=(0.0, 0.0, 0.0)):
        """Σ m (x − origin) × v + I ω, kg m² s⁻¹, shape (3,)."""
        orbital = self.mass @ np.cross(self.position - np.asarray(origin), self.velocity)
        return orbital + (self.inertia @ self.angular_velocity if self.rotating else 0.0)

    def potential_energy(self, gravity):
        """Σ m g z, J (z = 0 at the base's lowest position)."""
        return float(gravity * np.dot(self.mass, self.position[:, 2]))

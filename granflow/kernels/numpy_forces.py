"""The numpy reference kernel: accelerations of all grains, vectorised over grains and pairs
(stepped by ``granflow.kernels.numpy_stepper``).

The contact geometry (and its sign conventions) is ``granflow.kernels.contact_geometry``'s,
evaluated here on arrays of contacts and in the compiled kernel on one contact at a time; what
the two backends mirror rather than share is listed in ``granflow.kernels.numba_backend``.
"""
import attrs
import numpy as np

from granflow.config.schema import PAIR_TYPES
from granflow.geometry import NeighbourList
from granflow.kernels.contact_geometry import TOUCH_MARGIN
from granflow.kernels.numpy_friction import MECHANISMS, SideHistory
from granflow.kernels.numpy_laws import PairLaw

_XYZ = np.arange(3)


@attrs.define(eq=False)
class ContactForces:
    """Evaluates accelerations (m/s²) for the integrator and keeps what the last evaluation saw.

    The cell is its ``walls`` (``granflow.cells.Wall``, in the cell's order) and ``periods``.
    After each call: ``base_force`` (N, per grain, +z), ``base_velocity`` (m/s) and
    ``base_position`` (m) at that time; ``dissipation_power`` (W, all contacts),
    ``base_force_total`` (N), ``lid_force_total`` (N, +z: the vertical force of a lid that moves
    with the base on the grains, whose work is Σ F u_b dt), each per replica (shape (R,); grain i is in replica
    ``replica_of[i]`` and only meets grains of its own replica), and ``elastic_energy()`` (J,
    per replica; computed on demand from the contacts kept, as frames need it, steps do not);
    ``max_overlap_ratio`` (largest δ / r) and ``worst`` (a description of the contact with that
    overlap, for error messages).
    """

    radius: np.ndarray
    mass: np.ndarray
    grain_grain: PairLaw
    driver: object
    walls: tuple
    gravity: float
    neighbours: NeighbourList
    grain_wall: PairLaw = None
    grain_base: PairLaw = None
    grain_lid: PairLaw = None
    """The surface pair types' laws (None where the cell has no such wall); each pair type's law is
    a ``SpeciesPairLaws`` where its species pairs have several law classes."""
    replica_of: np.ndarray = None
    """Each grain's replica (default: all in replica 0)."""
    replicas: int = 1
    base_force: np.ndarray = None
    base_velocity: float = 0.0
    base_position: float = 0.0
    dissipation_power: np.ndarray = None
    contacts: list = None
    """The last evaluation's contacts, as (law, grains, overlaps, species pairs, geometry) per pair
    type that had any."""
    base_force_total: np.ndarray = None
    lid_force_total: np.ndarray = None
    max_overlap_ratio: float = 0.0
    worst: str = ""
    inverse_mass: np.ndarray = attrs.field(init=False)
    _no_contact: np.ndarray = attrs.field(init=False)
    _pairs_seen: int = attrs.field(default=-1, init=False)
    _reach: np.ndarray = attrs.field(default=None, init=False)
    _reach2: np.ndarray = attrs.field(default=None, init=False)
    log: object = None
    """A BaseContactLog to record grain–base episodes in, or None (e.g. while Gear starts)."""
    friction: dict = None
    """Per pair type, the ``ContactFriction`` of each species pair, in table order (None: frictionless)."""
    species: np.ndarray = None
    """Each grain's species index (default: all 0)."""
    species_count: int = 1
    """The number of species (grain–grain parameters are looked up at species_i S + species_j)."""
    inertia: np.ndarray = None
    """Moments of inertia (kg m², (N,)) when the grains rotate, else None."""
    dt: float = None
    """The time step (s): the slider histories advance by it at each committed evaluation."""
    commit: bool = False
    """Whether an evaluation advances the contact histories (a step) or not (a start)."""
    loss_power: np.ndarray = None
    """The last evaluation's dissipation power (W) per replica, pair type and mechanism, (R, 3, 3)
    (``PAIR_TYPES`` × ``MECHANISMS``)."""
    histories: dict = attrs.field(init=False, factory=dict)
    """The ``SideHistory`` of the pairs (``grain_grain``: rows follow the pair list) and of each
    wall k (``wall_<k>``: a row per grain) whose pair type has sub-models."""
    _working: dict = attrs.field(init=False, factory=dict)
    _spring_energy: np.ndarray = attrs.field(init=False, default=None)
    _torque: np.ndarray = attrs.field(init=False, default=None)
    _spin: np.ndarray = attrs.field(init=False, default=None)
    _inverse_inertia: np.ndarray = attrs.field(init=False, default=None)

    def __attrs_post_init__(self):
        self.inverse_mass = 1.0 / self.mass
        self._no_contact = np.zeros(self.replicas)
        self._no_contact.flags.writeable = False
        if self.replica_of is None:
            self.replica_of = np.zeros(len(self.radius), dtype=np.intp)
        if self.species is None:
            self.species = np.zeros(len(self.radius), dtype=np.intp)
        if self.inertia is not None:
            self._inverse_inertia = 1.0 / self.inertia
        frictions = {pair: entries for pair, entries in (self.friction or {}).items()
                     if any(friction.active for friction in entries)}
        if "grain_grain" in frictions:
            self.histories["grain_grain"] = SideHistory(frictions["grain_grain"], 0)
        for k, wall in enumerate(self.walls):
            if wall.pair in frictions:
                self.histories[f"wall_{k}"] = SideHistory(frictions[wall.pair], len(self.radius))

    def __call__(self, x, v, t):
        """Accelerations (m/s²) at positions x (m), velocities v (m/s) and time t (s); with
        rotating grains x and v are the state's (2N, 3) ``coordinates`` and ``rates`` and the
        angular accelerations (rad/s²) follow the accelerations."""
        n = len(self.radius)
        spin = v[n:] if self.inertia is not None else None
        x, v = x[:n], v[:n]
        force = np.zeros((n, 3))
        # a shared zero until a contact adds to it (the sums are replaced, never updated in place)
        self.dissipation_power = self.base_force_total = self.lid_force_total = self._no_contact
        self.loss_power = np.zeros((self.replicas, len(PAIR_TYPES), len(MECHANISMS)))
        self.contacts = []
        self.max_overlap_ratio, self.worst = 0.0, ""
        self._begin_friction(spin)
        self._grain_grain(x, v, force)
        self.base_force = np.zeros(n)
        z_b, u_b, _ = self.driver.motion(t)
        self.base_position, self.base_velocity = float(z_b), float(u_b)
        for k, wall in enumerate(self.walls):
            overlap = self._wall(k, wall, x, v, force)
            if wall.pair == "grain_base" and self.log is not None:
                self.log.record(t, overlap, v, self.base_velocity, self.base_force, spin)
        acceleration = force * self.inverse_mass[:, None]
        acceleration[:, 2] -= self.gravity
        if self.inertia is None:
            return acceleration
        return np.concatenate([acceleration, self._torque * self._inverse_inertia[:, None]])

    def _begin_friction(self, spin):
        """Before an evaluation: the angular velocities (rad/s), a zero torque sum and the
        histories to work on (copies unless the evaluation commits)."""
        if self.inertia is None:
            return
        n = len(self.radius)
        self._spin = spin
        self._torque = np.zeros((n, 3))
        self._spring_energy = np.zeros(self.replicas)
        self._working = self.histories if self.commit else {pair: h.copy() for pair, h in self.histories.items()}

    def _grain_grain(self, x, v, force):
        i, j = self.neighbours.pairs(x)
        if self._pairs_seen != self.neighbours.builds:  # a new pair list: its contact distances
            self._pairs_seen = self.neighbours.builds
            self._reach = self.radius[i] + self.radius[j]
            self._reach2 = self._reach * self._reach * TOUCH_MARGIN
        history = self._working.get("grain_grain")
        if history is not None:
            history.follow(i, j, len(x), self.neighbours.builds)
        d = self.neighbours.displacement(x, i, j) if any(self.neighbours.periods) else x[i] - x[j]
        dist2 = np.einsum("ij,ij->i", d, d)
        near = np.flatnonzero(dist2 < self._reach2)
        dist = np.sqrt(dist2[near])
        overlap = self._reach[near] - dist
        touching = near[overlap > 0.0]
        if history is not None:
            self._release("grain_grain", history, touching, lambda held: i[held])
        if touching.size == 0:
            return
        kept = overlap > 0.0
        i, j, d, dist, overlap = i[touching], j[touching], d[touching], dist[kept], overlap[kept]
        normal = d / dist[:, None]
        rate = -np.einsum("ij,ij->i", v[i] - v[j], normal)
        index = self.species[i] * self.species_count + self.species[j]
        radius_i, radius_j = self.radius[i], self.radius[j]
        geometry = None
        if history is not None or self.grain_grain.geometry_names():
            geometry = {"effective_radius": radius_i * radius_j / (radius_i + radius_j),
                        "effective_mass": 1.0 / (self.inverse_mass[i] + self.inverse_mass[j])}
        magnitude, dissipation = self.grain_grain.force(overlap, rate, index, geometry)
        pair_force = magnitude[:, None] * normal
        if history is not None:
            sizes = (radius_i, radius_j, radius_i - 0.5 * overlap, radius_j - 0.5 * overlap,
                     geometry["effective_radius"], geometry["effective_mass"], overlap)
            tangential, torque_i, torque_j = self._friction("grain_grain", history, touching, i, normal,
                                                            (v[i] - v[j], self._spin[i], self._spin[j]), sizes,
                                                            magnitude, index)
            pair_force = pair_force + tangential
            torques = np.stack([torque_i, torque_j], axis=1).ravel()  # in pair order, i then j (as the kernel)
            grains = np.stack([3 * i[:, None] + _XYZ, 3 * j[:, None] + _XYZ], axis=1).ravel()
            self._torque += np.bincount(grains, torques, 3 * len(x)).reshape(-1, 3)
        pair_force = pair_force.ravel()
        size = 3 * len(x)  # bincount sums each grain's components in pair order (as the compiled kernel)
        plus = np.bincount((3 * i[:, None] + _XYZ).ravel(), pair_force, size)
        minus = np.bincount((3 * j[:, None] + _XYZ).ravel(), pair_force, size)
        force += (plus - minus).reshape(-1, 3)
        self._account("grain_grain", i, dissipation, overlap, overlap / np.minimum(radius_i, radius_j),
                      lambda k: f"grains {i[k]} and {j[k]}", index, geometry)

    def _wall(self, k, wall, x, v, force):
        """Wall k's contacts (``wall``, a ``granflow.cells.Wall``): forces added to ``force``;
        returns the overlaps (m) of all grains (−inf where the wall's ``near`` test fails: none
        touches there), which the base's episode log takes."""
        shift, speed = (self.base_position, self.base_velocity) if wall.moves_with_base else (0.0, 0.0)
        overlaps = np.full(len(self.radius), -np.inf)
        near = np.flatnonzero(wall.primitive.near(x[:, 0], x[:, 1], x[:, 2], self.radius, shift, *wall.parameters))
        history = f"wall_{k}"
        if near.size == 0:
            self._release_surface(history, wall.pair, near)
            return overlaps
        overlap, n0, n1, n2, rate = wall.primitive.contact(x[near, 0], x[near, 1], x[near, 2], v[near, 0], v[near, 1],
                                                           v[near, 2], self.radius[near], shift, speed,
                                                           *wall.parameters)
        overlaps[near] = overlap
        kept = overlap > 0.0
        touching = near[kept]
        self._release_surface(history, wall.pair, touching)
        if touching.size == 0:
            return overlaps
        overlap, rate = overlap[kept], rate[kept]
        normal = np.column_stack([np.broadcast_to(component, near.shape)[kept] for component in (n0, n1, n2)])
        index, geometry = self.species[touching], self._surface_geometry(touching)
        law = getattr(self, wall.pair)
        magnitude, dissipation = law.force(overlap, rate, index, geometry)
        force[touching] += magnitude[:, None] * normal
        if wall.pair == "grain_base":
            self.base_force[touching] = magnitude
            self.base_force_total = np.bincount(self.replica_of[touching], magnitude, self.replicas)
        elif wall.moves_with_base:  # a lid moving with the base works on the grains
            self.lid_force_total = self.lid_force_total + np.bincount(self.replica_of[touching],
                                                                      magnitude * normal[:, 2], self.replicas)
        if history in self._working:
            relative = v[touching] - np.array([0.0, 0.0, speed])
            self._surface_friction(history, wall.pair, touching, normal, relative, overlap, magnitude, force, index)
        self._account(wall.pair, touching, dissipation, overlap, overlap / self.radius[touching],
                      lambda m: f"grain {touching[m]} and {wall.name}", index, geometry)
        return overlaps

    def _surface_geometry(self, grains):
        """R_eff (m) and m_eff (kg) of ``grains`` against a wall or the base: their own."""
        return {"effective_radius": self.radius[grains], "effective_mass": self.mass[grains]}

    def _surface_friction(self, history, pair, grains, normal, relative, overlap, magnitude, force, index):
        """Friction of ``grains`` touching a wall (its ``history`` key and pair type; unit normals
        towards the grains, velocities relative to the wall, m/s; species-pair ``index``): forces
        and torques added to theirs."""
        radius = self.radius[grains]
        sizes = (radius, 0.0, radius, 0.0, radius, 1.0 / self.inverse_mass[grains], overlap)  # m as the kernel has it
        tangential, torque, _ = self._friction(pair, self._working[history], grains, grains, normal,
                                               (relative, self._spin[grains], (0.0, 0.0, 0.0)), sizes, magnitude,
                                               index)
        force[grains] += tangential
        self._torque[grains] += torque

    def _friction(self, pair, history, rows, grains, normal, motion, sizes, magnitude, index):
        """The friction of contacts (history ``rows``, the first body's ``grains``, species pairs
        ``index``): (F_t, τ_i, τ_j), (P, 3) each; their losses and stored energy are accounted
        to the grains' replicas."""
        tangential, torque_i, torque_j, losses, energy = history.evaluate(rows, normal, motion, sizes, magnitude,
                                                                           self.dt, index)
        replica = self.replica_of[grains]
        kind = PAIR_TYPES.index(pair)
        for mechanism in (1, 2):
            self._add_loss(kind, mechanism, np.bincount(replica, losses[:, mechanism - 1], self.replicas))
        self._spring_energy = self._spring_energy + np.bincount(replica, energy, self.replicas)
        return tangential, torque_i, torque_j

    def _release_surface(self, key, pair, touching):
        """Zero the rows of wall history ``key`` (pair type ``pair``) of the grains not in ``touching``."""
        history = self._working.get(key)
        if history is not None:
            self._release(pair, history, touching, lambda held: held)

    def _release(self, pair, history, touching, grains_of):
        """Zero the rows not in ``touching``; the energy they held is dissipated, in the
        replicas of their grains (``grains_of(rows)``)."""
        held, (tangential, rolling) = history.release_untouched(touching)
        if held.size:
            replica = self.replica_of[grains_of(held)]
            kind = PAIR_TYPES.index(pair)
            self._add_loss(kind, 1, np.bincount(replica, tangential / self.dt, self.replicas))
            self._add_loss(kind, 2, np.bincount(replica, rolling / self.dt, self.replicas))

    def _add_loss(self, kind, mechanism, power):
        """Add a dissipation power (W, per replica) of one pair type and mechanism."""
        self.loss_power[:, kind, mechanism] += power
        self.dissipation_power = self.dissipation_power + power

    def elastic_energy(self):
        """Elastic energy (J) stored in the last evaluation's contacts (normal springs, and the
        tangential and rolling springs), per replica."""
        energy = np.zeros(self.replicas)
        for law, grains, overlap, index, geometry in self.contacts:
            energy = energy + np.bincount(self.replica_of[grains], law.energy(overlap, index, geometry), self.replicas)
        if self._spring_energy is not None:
            energy = energy + self._spring_energy
        return energy

    def _account(self, pair, grains, dissipation, overlap, ratio, describe, index, geometry):
        """Add contacts' damping power (W) to their grains' replicas and keep their overlaps (m),
        species pairs and geometry (for their elastic energy)."""
        law = getattr(self, pair)
        power = np.bincount(self.replica_of[grains], dissipation, self.replicas)
        self.dissipation_power = self.dissipation_power + power
        self.loss_power[:, PAIR_TYPES.index(pair), 0] += power
        self.contacts.append((law, grains, overlap, index, geometry))
        k = int(np.argmax(ratio))
        if ratio[k] > self.max_overlap_ratio:
            self.max_overlap_ratio = float(ratio[k])
            self.worst = describe(k)

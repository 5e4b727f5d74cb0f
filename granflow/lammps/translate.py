"""A granflow run as LAMMPS commands (GRANULAR package), for ``run.backend: lammps``.

``check_translatable(config)`` (part of the config's checks when the backend is lammps, so
``granflow validate`` runs it too) refuses, with one ConfigError naming the key, what LAMMPS
cannot express as granflow means it; ``Translation(simulation)`` holds the commands of a run that it
can: the box and the walls (``cell_commands``), the grains' contact models and integration
(``model_commands``), and the per-step reductions the run reads back (``reduction_commands``).

How granflow's models map to LAMMPS' (``pair granular``, ``fix wall/gran``; SI units):

- hertz (K form) F = K δ^{3/2}: ``hertz K/√R_L 0``; kuwabara_kono F = K δ^{3/2} + γ δ^{1/2} dδ/dt:
  ``hertz K/√R_L γ/(m_eff √R_L) damping viscoelastic``; linear F = k δ + η dδ/dt:
  ``hooke k η damping velocity``. LAMMPS' Hertz force is k_n a δ with a = √(R_L δ), so these
  are granflow's forces exactly; R_L is LAMMPS' effective radius of the contact (r_i r_j/(r_i
  + r_j) between grains, r at a plane, 2 R r/(2 R − r) at the inside of a cylinder of radius R,
  whose contact radius LAMMPS takes as −2R). Every model has ``limit_damping``: granflow clips
  the normal force at zero.
- tangential linear_nohistory, linear_history, mindlin, mindlin_rescale, and rolling sds, with
  their stiffness, friction coefficient and history as LAMMPS' sub-models of those names. LAMMPS
  gives the tangential damping as a multiple x of the normal damping coefficient, so granflow's
  γ_t (N s/m) maps exactly when it is 0 or the normal law is linear (x = γ_t/η); mindlin's G*
  becomes G* √(R_g/R_L), R_g granflow's effective radius (the grain's at a wall), so that k_t =
  8 G* √(R_g δ) as granflow has it.
- the sine driver is ``wiggle z`` of the base (and of a lid that moves with it): LAMMPS moves a
  wall by A (1 − cos ω τ), τ the time since the wall was made; granflow's base is at
  a (1 − sin(ω t + φ)), so the walls are made ``shift_steps`` empty steps before the grains,
  the nearest whole number of steps to (φ − π/2 mod 2π)/ω (the phases then differ by at most
  ω dt/2).
"""
import math

from granflow.cells.primitives import Plane, VerticalCylinder
from granflow.config.contacts import pair_effective
from granflow.errors import ConfigError

NORMAL_LAWS = ("hertz", "kuwabara_kono", "linear")
"""granflow's normal laws with a LAMMPS counterpart (K forms)."""
CELLS = ("cylinder", "box")
DRIVERS = ("sine", "static")
AXES = "xyz"


def check_translatable(config):
    """A ConfigError naming the key of the first thing in ``config`` that LAMMPS cannot run as
    granflow would."""
    run, grains = config.run, config.grains
    if run.replicas > 1:
        raise ConfigError("run.replicas", f"{run.replicas} replicas: run.backend lammps runs one bed (use a sweep "
                                          "over run.seed for independent beds)")
    if len(grains.species) > 1:
        raise ConfigError("grains", f"{len(grains.species)} species: run.backend lammps runs beds of one species")
    if not isinstance(grains.species[0].radius, (int, float)):
        raise ConfigError(grains.key(0, "radius"), "a radius distribution: run.backend lammps takes one radius "
                                                   "(its Hertz constant is per pair of grain types)")
    if config.integrator.name != "velocity_verlet":
        raise ConfigError("integrator.type", f"{config.integrator.name!r}: run.backend lammps integrates by "
                                             "velocity Verlet (fix nve/sphere)")
    if config.driver.name not in DRIVERS:
        raise ConfigError("driver.type", f"{config.driver.name!r} has no LAMMPS counterpart (run.backend lammps "
                                         f"drives {' and '.join(DRIVERS)})")
    if config.cell.name not in CELLS:
        raise ConfigError("cell.type", f"{config.cell.name!r} has no LAMMPS counterpart (run.backend lammps "
                                       f"builds {' and '.join(CELLS)} cells)")
    if config.output.checkpoint_interval is not None:
        raise ConfigError("output.checkpoint_interval", "run.backend lammps does not checkpoint (LAMMPS keeps the "
                                                        "contact histories): set it to null (--set "
                                                        "output.checkpoint_interval=null)")
    for k, diagnostic in enumerate(config.diagnostics):
        if diagnostic.needs_episode_details:
            raise ConfigError(f"diagnostics.{k}", f"{diagnostic.name} needs each grain-base contact episode's "
                                                  "velocities and work, which run.backend lammps does not log "
                                                  "(leave it out of diagnostics)")
    for pair in config.pair_types:  # each model translated once: what it cannot say is refused
        for entry in config.pair_models[pair].table:
            contact_words(entry.contact, entry.effective_radius, entry.effective_radius, entry.effective_mass,
                          entry.path)


def _number(value):
    """A float as LAMMPS reads it back exactly (repr: the shortest round-tripping digits)."""
    return repr(float(value))


def contact_words(contact, lammps_radius, granflow_radius, mass, path):
    """LAMMPS' granular model words for granflow's PairContact ``contact`` at a contact of
    LAMMPS' effective radius ``lammps_radius`` (m), granflow's ``granflow_radius`` (m) and
    effective mass ``mass`` (kg); ``path`` its config key, for errors."""
    law = contact.law
    if law.name not in NORMAL_LAWS:
        raise ConfigError(f"{path}.type", f"law {law.name!r} has no LAMMPS counterpart (run.backend lammps "
                                          f"translates {', '.join(NORMAL_LAWS)})")
    if law.name == "linear":
        words, damping = ["hooke", _number(law.stiffness), _number(law.damping), "damping", "velocity"], law.damping
    else:
        root = math.sqrt(lammps_radius)
        gamma = law.damping if law.name == "kuwabara_kono" else 0.0
        words = ["hertz", _number(law.stiffness / root), _number(gamma / (mass * root)), "damping", "viscoelastic"]
        damping = None  # the viscoelastic coefficient varies with the overlap
    tangential, rolling = contact.friction.tangential, contact.friction.rolling
    if tangential is None:
        words += ["tangential", "linear_nohistory", "0.0", "0.0"]
    else:
        multiple = _damping_multiple(tangential.damping, damping, f"{path}.tangential.damping")
        if tangential.name == "linear_nohistory":
            words += ["tangential", "linear_nohistory", multiple, _number(tangential.friction)]
        elif tangential.name == "linear_history":
            words += ["tangential", "linear_history", _number(tangential.stiffness), multiple,
                      _number(tangential.friction)]
        elif tangential.name in ("mindlin", "mindlin_rescale"):
            modulus = tangential.shear_modulus * math.sqrt(granflow_radius / lammps_radius)
            words += ["tangential", tangential.name, _number(modulus), multiple, _number(tangential.friction)]
        else:
            raise ConfigError(f"{path}.tangential.type", f"{tangential.name!r} has no LAMMPS counterpart")
    if rolling is not None:
        if rolling.name != "sds":
            raise ConfigError(f"{path}.rolling.type", f"{rolling.name!r} has no LAMMPS counterpart")
        words += ["rolling", "sds", _number(rolling.stiffness), _number(rolling.damping), _number(rolling.friction)]
    return " ".join(words + ["limit_damping"])


def _damping_multiple(gamma, normal, key):
    """LAMMPS' tangential damping x (a multiple of the normal damping ``normal``, N s/m, None when
    it varies with the overlap) for granflow's γ_t = ``gamma`` (N s/m)."""
    if gamma == 0.0:
        return "0.0"
    if normal:
        return _number(gamma / normal)
    raise ConfigError(key, f"{gamma:g} N s/m: LAMMPS scales the tangential damping by the normal damping, which "
                           "this normal law does not keep constant (run.backend lammps takes 0 here, or a linear law)")


class Translation:
    """The LAMMPS commands of ``simulation``'s run (its config checked by ``check_translatable``).

    Atom type 1 is the one species; the walls are fixes named ``wall<k>`` in the cell's wall
    order, the base's and a moving lid's with a per-atom ``contacts`` array (their forces on the
    grains); ``shift_steps`` empty steps run between ``cell_commands`` and the grains."""

    def __init__(self, simulation):
        s = self.simulation = simulation
        config = s.config
        self.radius = float(s.state.radius[0])
        self.mass = float(s.state.mass[0])
        self.driver = config.driver
        moving = self.driver.name == "sine"
        self.amplitude = self.driver.a if moving else 0.0
        self.omega = self.driver.omega if moving else 0.0
        shift = (self.driver.phase_offset - 0.5 * math.pi) % (2.0 * math.pi) / self.omega if moving else 0.0
        self.shift_steps = round(shift / s.dt)
        self.base_lead = self.shift_steps * s.dt - shift
        """s: how far LAMMPS' base is ahead of granflow's in time (|lead| ≤ dt/2)."""
        self.walls = s.walls
        self.base = next((k for k, wall in enumerate(self.walls) if wall.pair == "grain_base"), None)
        self.lid = next((k for k, wall in enumerate(self.walls) if wall.pair == "grain_lid" and wall.moves_with_base),
                        None)

    def cell_commands(self):
        """Units, the box, the grains' pair style and the walls, before any grain exists."""
        config, s = self.simulation.config, self.simulation
        cell = config.cell
        low, high = self._box()
        boundary = ["p" if period else ("f" if k < 2 and self._walled(k) else "m")
                    for k, period in enumerate(cell.periods)]
        grain = config.pair_models["grain_grain"].table[0]
        commands = ["units si", "atom_style sphere", "atom_modify map array", f"boundary {' '.join(boundary)}",
                    "newton off", "comm_modify vel yes",
                    "region box block " + " ".join(f"{_number(a)} {_number(b)}" for a, b in zip(low, high))
                    + " units box",
                    "create_box 1 box",
                    "pair_style granular",
                    "pair_coeff 1 1 " + contact_words(grain.contact, pair_effective(self.radius, self.radius),
                                                      grain.effective_radius, grain.effective_mass, grain.path)]
        for k, wall in enumerate(self.walls):
            commands += self._wall_commands(k, wall)
        commands += [f"timestep {_number(s.dt)}",
                     f"neighbor {_number(s.forces.neighbours.skin)} bin", "neigh_modify delay 0 every 1 check yes",
                     "fix integrate all nve/sphere"]
        if config.run.gravity > 0.0:
            commands.append(f"fix gravity all gravity {_number(config.run.gravity)} vector 0 0 -1")
        return commands

    def _walled(self, axis):
        """Whether a wall bounds the cell along horizontal ``axis`` (0 x, 1 y)."""
        for wall in self.walls:
            if wall.primitive is VerticalCylinder:
                return True
            if wall.primitive is Plane and wall.parameters[axis] != 0.0:
                return True
        return False

    def _box(self):
        """LAMMPS' initial box (low and high corners, m): the periodic box along periodic axes, the
        cell's walls along walled ones, the grains (with a margin) elsewhere."""
        cell, state = self.simulation.config.cell, self.simulation.state
        x, r = state.position, self.radius
        low = [float(x[:, k].min()) - 2.0 * r for k in range(3)]
        high = [float(x[:, k].max()) + 2.0 * r for k in range(3)]
        for k in range(2):
            if self._walled(k) and not cell.periods[k]:
                half = cell.radius if cell.name == "cylinder" else 0.5 * cell.size[k]
                low[k], high[k] = -half, half
        for k, period in enumerate(cell.periods):
            if period:
                low[k], high[k] = cell.origin[k], cell.origin[k] + period
        if self.base is not None:
            low[2] = min(low[2], -r)
        return low, high

    def _wall_commands(self, k, wall):
        """The fix (and region) of wall ``k``."""
        config = self.simulation.config
        entry = config.pair_models[wall.pair].table[0]
        if wall.primitive is VerticalCylinder:
            (radius,) = wall.parameters
            words = contact_words(entry.contact, 2.0 * radius * self.radius / (2.0 * radius - self.radius),
                                  entry.effective_radius, entry.effective_mass, entry.path)
            return [f"region cell{k} cylinder z 0 0 {_number(radius)} INF INF side in open 1 open 2 units box",
                    f"fix wall{k} all wall/gran/region granular {words} region cell{k}"]
        if wall.primitive is not Plane:
            raise ConfigError("cell.type", f"{wall.name} ({wall.primitive.name}) has no LAMMPS counterpart")
        normal, offset = wall.parameters[:3], wall.parameters[3]
        axes = [a for a, component in enumerate(normal) if component != 0.0]
        if len(axes) != 1 or abs(normal[axes[0]]) != 1.0:
            raise ConfigError("cell.type", f"{wall.name}: only planes normal to x, y or z have a LAMMPS counterpart")
        axis = axes[0]
        position = _number(offset * normal[axis])
        sides = f"{position} NULL" if normal[axis] > 0.0 else f"NULL {position}"
        words = contact_words(entry.contact, self.radius, entry.effective_radius, entry.effective_mass, entry.path)
        command = f"fix wall{k} all wall/gran granular {words} {AXES[axis]}plane {sides}"
        if wall.moves_with_base and self.amplitude > 0.0:
            command += f" wiggle z {_number(self.amplitude)} {_number(1.0 / self.driver.frequency)}"
        if k in (self.base, self.lid):
            command += " contacts"
        return [command]

    def reduction_commands(self, episodes=True):
        """The per-step sums the run reads back, made after the grains: the base's power
        Σ F_z u_b (``base_power``) and a moving lid's (``lid_power``), each a running mean kept
        by ``fix ave/time`` (sampled at the end of every step and once at the first run's set-up,
        where the factor (step > shift) makes it 0, as granflow counts the work of the steps it
        takes); with ``episodes``, each grain's count of ended base contacts (``episodes``, per
        atom; ``touched`` holds whether it touched the base the step before)."""
        s = self.simulation
        speed = f"{_number(self.amplitude * self.omega)}*sin({_number(self.omega)}*step*{_number(s.dt)})"
        commands = [f"variable speed equal {speed}*(step>{self.shift_steps})"]
        for name, k in (("base", self.base), ("lid", self.lid)):
            if k is not None:
                commands += [f"compute {name}_force all reduce sum f_wall{k}[4]",
                             f"variable {name}_power equal c_{name}_force*v_speed",
                             f"fix {name}_power all ave/time 1 1 1 v_{name}_power ave running"]
        if episodes and self.base is not None:  # episodes is evaluated before touched is updated
            commands += [f"variable episodes atom f_episodes+f_touched*(f_wall{self.base}[1]==0)",
                         "fix episodes all store/state 1 v_episodes",
                         f"fix touched all store/state 1 f_wall{self.base}[1]"]
        return commands

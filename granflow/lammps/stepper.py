"""The LAMMPS stepper: ``run.backend: lammps`` advances a Simulation on LAMMPS' GRANULAR package.

The Simulation around it is the same as on granflow's own backends: its bed (inserted by granflow,
so both codes start from the same grains), run loop, frames, diagnostics and summaries. Each
``advance`` is one LAMMPS ``run`` whose state is read back into the Simulation's:

- positions (unwrapped by their image counts in a periodic cell), velocities and angular
  velocities;
- the base's work Σ F_z u_b dt and a moving lid's, summed over every step inside LAMMPS
  (``Translation.reduction_commands``), exact as granflow's own;
- the grain–base contact episodes that ended, as the grains they belong to (their count per grain,
  kept per step inside LAMMPS): what the heat flux counts; diagnostics that need each episode's
  velocities refuse the backend (``granflow.lammps.translate.check_translatable``);
- the elastic energy, the largest overlap (the guard, checked at the end of each ``run`` rather
  than each step) from granflow's own force evaluation at the state read back; granflow's
  evaluation has no tangential springs, so a frictional bed's tangential elastic energy (a
  small part of the elastic, itself far below the kinetic) is left out.

LAMMPS does not report the energy its contacts dissipate: the stepper books the dissipation as
what the energy balance leaves, the boundaries' work less the energy change (``dissipated`` is
inferred, so the heat flux's error is estimated as on the other backends), and the summary's
energy balance residual and dissipation split are NaN (``measures_dissipation``).

On several MPI ranks (``mpirun -n K granflow run``) every rank runs this Simulation; LAMMPS
splits the bed, every rank reads the whole state back, and rank 0 alone writes the output
(``writes_output``).
"""
import time

import numpy as np

from granflow.errors import InputError
from granflow.lammps.library import open_lammps
from granflow.lammps.translate import Translation

IMAGE_BITS, IMAGE_MASK, IMAGE_MAX = 10, 1023, 512
"""LAMMPS' packing of a 32-bit image flag (``imageint`` of the default ``smallbig`` build)."""


class LammpsEpisodeLog:
    """The grain–base contact episodes that ended since the last ``drain``, from LAMMPS' per-grain
    counts: ``drain()`` gives ``{"grain": indices}``, each grain's index once per episode (the
    only field LAMMPS provides)."""

    def __init__(self, stepper):
        self.stepper = stepper
        self.counted = np.zeros(stepper.simulation.state.count)

    def drain(self):
        counts = self.stepper.episode_counts()
        ended = np.rint(counts - self.counted).astype(np.int64)
        self.counted = counts
        return {"grain": np.repeat(np.arange(len(counts)), ended)}


class LammpsStepper:
    """Advances a Simulation on LAMMPS; the contract of ``NumpyStepper`` without checkpoints
    (``granflow.lammps.translate.check_translatable`` refuses them)."""

    measures_dissipation = False

    def __init__(self, simulation):
        s = self.simulation = simulation  # its config passed check_translatable (granflow.config.schema)
        self.translation = Translation(s)
        self.lammps, self.rank = open_lammps()
        self.commands = []
        """The commands LAMMPS was given, in order (the grains are made through the library between them)."""
        self.writes_output = self.rank == 0
        self.ranks = int(self.lammps.extract_setting("world_size"))
        """LAMMPS' MPI ranks."""
        self.accelerations = s.forces  # (x, v, t) -> m/s²: the integrator's start (LAMMPS integrates)
        self._command(self.translation.cell_commands())
        if self.translation.shift_steps:
            self._command([f"run {self.translation.shift_steps}"])  # the walls' phase (no grains yet)
        self._create_grains()
        self.counts_episodes = any(diagnostic.needs_base for diagnostic in s.config.diagnostics)
        """Whether LAMMPS counts each grain's base contacts (for the diagnostics of the base; it
        costs about a fifth of a step of the 1000-grain bed)."""
        self._command(self.translation.reduction_commands(episodes=self.counts_episodes))
        self.started = False
        self.run_seconds = 0.0
        """Wall time (s) inside LAMMPS' runs: its steps, without reading the state back."""
        self.sums = {name for name, k in (("base_power", self.translation.base), ("lid_power", self.translation.lid))
                     if k is not None}
        """The power fixes of the walls that work on the grains (the base's, a moving lid's)."""
        s.base_log = LammpsEpisodeLog(self)
        self._evaluate()

    @property
    def file_attributes(self):
        """What a run file records of LAMMPS: its version, ranks, the commands it was given and
        the time (s) by which its base leads granflow's (the phase rounded to whole steps)."""
        t = self.translation
        return {"lammps_version": int(self.lammps.version()),
                "lammps_ranks": self.ranks,
                "lammps_commands": "\n".join(self.commands),
                "lammps_base_lead": t.base_lead,
                "dissipated_energy_source": "inferred: the base's and lid's work less the bed's energy change "
                                            "(LAMMPS does not report its contacts' dissipation)"}

    def _command(self, commands, stepping=False):
        """Give LAMMPS ``commands``; an error of its is one line: a NumericalError of the run
        when it stops ``stepping`` the grains (lost atoms: a step too long), else an InputError
        naming the command (the translation does not suit this LAMMPS)."""
        for command in commands:
            try:
                self.lammps.command(command)
            except Exception as exc:  # the lammps module raises Exception with LAMMPS' message
                message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
                if stepping:
                    self.simulation.fail(f"LAMMPS stopped within the next {command.split()[1]} steps ({message})")
                raise InputError(f"LAMMPS refused {command!r}: {message}") from None
        self.commands += commands

    def _create_grains(self):
        """The Simulation's grains as atoms 1..N of type 1, with its radii and masses (their
        positions and velocities are set again at the first ``advance``)."""
        state = self.simulation.state
        n = state.count
        x = np.ascontiguousarray(state.position, dtype=float).ravel()
        v = np.ascontiguousarray(state.velocity, dtype=float).ravel()
        self.lammps.create_atoms(n, list(range(1, n + 1)), [1] * n, x.tolist(), v.tolist())
        self._scatter("radius", state.radius)
        self._scatter("rmass", state.mass)

    def _scatter(self, name, values):
        """Per-atom ``name`` of atoms 1..N set from ``values`` (N or (N, k) floats), on every rank."""
        values = np.ascontiguousarray(values, dtype=float).ravel()
        self.lammps.scatter_atoms(name, 1, values.size // self.simulation.state.count, np.ctypeslib.as_ctypes(values))

    def _gather(self, name, count, integer=False):
        """Per-atom ``name`` of atoms 1..N on every rank, shape (N, count) (a copy of LAMMPS' buffer)."""
        data = self.lammps.gather_atoms(name, 0 if integer else 1, count)
        return np.ctypeslib.as_array(data)[: self.simulation.state.count * count].reshape(-1, count).copy()

    def _per_atom(self, name):
        """Per-atom fix or compute ``name`` (f_ID, c_ID) of atoms 1..N on every rank, (N,)."""
        data = self.lammps.gather(name, 1, 1)
        return np.ctypeslib.as_array(data)[: self.simulation.state.count].astype(float)

    def episode_counts(self):
        """Each grain's count of ended base contacts since the grains were made, (N,) (zeros when
        no diagnostic observes the base: LAMMPS does not count them then)."""
        return self._per_atom("f_episodes") if self.counts_episodes else np.zeros(self.simulation.state.count)

    def _work(self, name):
        """The work (J) on the grains of the wall whose power fix is ``name`` (0 without that
        wall): the running mean of its power over the samples since it was made (one at the
        first run's set-up, zero, and one per step) times their count and dt."""
        if name not in self.sums or not self.started:
            return 0.0
        from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR

        mean = self.lammps.extract_fix(name, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
        return mean * (self.simulation.step_count + 1) * self.simulation.dt

    @property
    def elastic_energy(self):
        """Elastic energy (J) of the normal springs at the state read back, shape (1,)."""
        return self.simulation.forces.elastic_energy()

    @property
    def neighbour_builds(self):
        return int(self.lammps.get_thermo("nbuild"))

    def advance(self, steps):
        s = self.simulation
        if steps <= 0:
            return
        if not self.started:  # the state as the user left it before the run (Simulation: "adjust state")
            self._scatter("x", s.state.position)
            self._scatter("v", s.state.velocity)
            self._scatter("omega", s.state.angular_velocity)
            self._evaluate()
        before = sum(s.energies())
        work = (self._work("base_power"), self._work("lid_power"))
        start = time.perf_counter()
        self._command([f"run {steps} pre {'no' if self.started else 'yes'} post no"], stepping=True)
        self.run_seconds += time.perf_counter() - start
        self.started = True
        s.step_count += steps
        s.state.t = s.step_count * s.dt
        self._read_state()
        self._evaluate()
        base, lid = self._work("base_power") - work[0], self._work("lid_power") - work[1]
        s.base_work += base
        s.lid_work += lid
        s.dissipated += base + lid - (sum(s.energies()) - before)

    def _read_state(self):
        state, cell = self.simulation.state, self.simulation.config.cell
        x = self._gather("x", 3)
        if any(cell.periods):
            image = self._gather("image", 1, integer=True)[:, 0].astype(np.int64)
            boxes = np.column_stack([(image & IMAGE_MASK) - IMAGE_MAX, ((image >> IMAGE_BITS) & IMAGE_MASK) - IMAGE_MAX,
                                     (image >> 2 * IMAGE_BITS) - IMAGE_MAX])
            x = x + boxes * np.asarray(cell.periods, dtype=float)
        state.position[:] = x
        state.velocity[:] = self._gather("v", 3)
        if state.rotating:
            state.angular_velocity[:] = self._gather("omega", 3)

    def _evaluate(self):
        """granflow's force evaluation at the state (the elastic energy, the base, the guard)."""
        s = self.simulation
        s.forces(s.state.coordinates, s.state.rates, s.step_count * s.dt)
        self.base_position, self.base_velocity = (float(value) for value in s.driver.motion(s.step_count * s.dt)[:2])
        if not s.forces.max_overlap_ratio <= s.config.run.max_overlap:
            s.fail_overlap(s.forces.max_overlap_ratio, s.forces.worst)

"""The run loop: a config composed into a state, a force kernel, an integrator and a writer."""
import attrs
import numpy as np

from granflow.energy_balance import balance_variables, dissipation_variables, warn_if_unbalanced
from granflow.errors import ConfigError, InputError, NumericalError
from granflow.geometry import NeighbourList, initial_bed
from granflow.progress import progress_bar
from granflow.io.checkpoint import first_difference, remove_checkpoint, resume_state, write_checkpoint
from granflow.io.layout import without_neutral_settings
from granflow.kernels import make_stepper
from granflow.kernels.base_contacts import BaseContactLog
from granflow.config.schema import PAIR_TYPES
from granflow.kernels.numpy_forces import ContactForces
from granflow.kernels.numpy_friction import MECHANISMS
from granflow.kernels.numpy_laws import PairLaw
from granflow.run_summary import MEASUREMENT_TIME, TIME_STEP
from granflow.state import ParticleState
from granflow.timestep import resolve_time_step
from granflow.variable import Variable


@attrs.frozen
class RunPlan:
    """Step counts of a run: settling, one output interval, the intervals measured, and the
    steps between checkpoints."""

    settle_steps: int
    interval_steps: int
    intervals: int
    checkpoint_steps: int


@attrs.frozen
class IntervalRecord:
    """What one output interval of the measurement adds up to (given to each diagnostic).

    ``start``/``end`` in s; ``base_work`` (J) the exact work the base did on the grains,
    Σ F_z u_b dt over the interval's steps; ``dissipated`` (J) the work of all contact damping;
    ``energy`` (J) the bed's kinetic, potential and elastic energy at its end; ``steps`` the
    number of time steps; ``episodes`` the grain–base contact episodes that ended
    in it (see ``granflow.kernels.base_contacts``); ``state`` the ParticleState at its end;
    ``lid_work`` (J) the work of a lid that moves with the base (0 for a fixed lid or none).
    """

    start: float
    end: float
    base_work: float
    dissipated: float
    energy: float
    steps: int
    episodes: dict
    state: object
    lid_work: float = 0.0
    losses: object = None
    """J, (pair types, mechanisms): the interval's dissipation split (``PAIR_TYPES`` ×
    ``granflow.kernels.numpy_friction.MECHANISMS``)."""


@attrs.frozen
class Replica:
    """Replica ``index`` of a run: its grains are ``grains`` (a slice of the state) and its
    initial bed is the one a single run with seed ``seed`` inserts."""

    index: int
    seed: int
    grains: slice


class Simulation:
    """A run of one config. Build it, optionally adjust ``state`` (positions and velocities),
    then call ``run()``.

    With ``run.replicas: R`` the state holds R independent beds (replica r inserted with seed
    ``run.seed + r``) under the same base motion: grains meet only grains of their own replica,
    the accumulators (``base_work``, ``dissipated``, energies) have one entry per replica, each
    replica has its own diagnostics, and the summaries are combined over the replicas with
    their spread (``granflow.diagnostics.replicas``). Each replica evolves exactly as the
    single run with its seed.

    The run loop, per time step (``advance`` → ``NumpyStepper.advance``; the compiled
    ``NumbaStepper`` fuses the same steps, in the same order, into one kernel call per chunk of steps)::

        integrator.step(x, v, t, dt, forces)      # forces(x, v, t): neighbour list (rebuilt when a
                                                  #   grain moved > (skin/2)/√3 along an axis),
                                                  #   grain–grain, side-wall and base contacts,
                                                  #   gravity -> accelerations
        t = step * dt
        base_work  += Σ_i F_base,i · u_b(t) · dt  # exact work of the base, from the same forces
        dissipated += P_damping(t) · dt           #   (both per replica)
        guard: largest overlap / radius <= run.max_overlap, else stop with NumericalError

    and around it (``run``)::

        start the integrator (one force evaluation), or reload a checkpoint (resume)
        settle for run.settle (nothing recorded), checkpointing every output.checkpoint_interval
        write frame 0; then for each output interval of run.duration:
            advance the interval's steps; check every value is finite
            write a frame (positions, velocities, base, energies, cumulative work) and flush
            hand the interval's record to every diagnostic; checkpoint if due;
            stop early if a diagnostic has what it needs
        write the summaries (base power per area, energy balance, diagnostics' results); close
    """

    def __init__(self, config, registry=None):
        from granflow.registry import get_registry

        self.config = config
        self.registry = registry or get_registry()
        self.dt = resolve_time_step(config)
        self.driver = config.driver
        self.integrator = attrs.evolve(config.integrator)
        grains, self.replicas = config.grains, config.run.replicas
        self.replica_list = [Replica(r, config.run.seed + r, slice(r * grains.count, (r + 1) * grains.count))
                             for r in range(self.replicas)]
        self.diagnostics = [[attrs.evolve(d) for d in config.diagnostics] for _ in self.replica_list]
        self.replica_of = np.repeat(np.arange(self.replicas), grains.count)
        beds = [initial_bed(config, replica.seed) for replica in self.replica_list]
        radius, mass = (np.concatenate([bed[k] for bed in beds]) for k in (2, 3))
        factor = np.tile(grains.per_grain("inertia_factor"), self.replicas)
        inertia = factor * mass * radius**2 if config.rotating else None
        self.state = ParticleState(np.concatenate([bed[0] for bed in beds]), np.concatenate([bed[1] for bed in beds]),
                                   radius, mass, inertia=inertia, species=np.concatenate([bed[4] for bed in beds]))
        self.walls = config.cell.walls(self.driver.stroke)
        """The cell's walls (``granflow.cells.Wall``), in the order both backends evaluate them."""
        self.forces = ContactForces(
            radius=self.state.radius, mass=self.state.mass,
            **{pair: PairLaw.of(config.pair_models[pair].default.law,
                                [contact.law for contact in config.pair_models[pair].contacts])
               for pair in config.pair_types},
            driver=self.driver, walls=self.walls, gravity=config.run.gravity, replica_of=self.replica_of,
            replicas=self.replicas,
            neighbours=NeighbourList(2.0 * radius.max(), config.run.skin * radius.min(), group_size=grains.count,
                                     radius=radius if radius.min() < radius.max() else None,
                                     periods=config.cell.periods, origin=config.cell.origin),
            friction={pair: [contact.friction for contact in config.pair_models[pair].contacts]
                      for pair in config.pair_types},
            species=self.state.species, species_count=len(grains.species), inertia=inertia, dt=self.dt)
        self.step_count = 0
        self.checkpoint_step = 0
        self.intervals_done = None  # None while settling, then output intervals measured
        self.measure_start = 0.0
        self.energy_start = None
        self.base_work = np.zeros(self.replicas)
        self.lid_work = np.zeros(self.replicas)
        """J per replica: the work of a lid that moves with the base (zero for a fixed lid or none)."""
        self.dissipated = np.zeros(self.replicas)
        self.losses = np.zeros((self.replicas, len(PAIR_TYPES), len(MECHANISMS)))
        self.base_log = BaseContactLog(self.state.count, self.dt)
        self.backend, self.stepper = make_stepper(self)

    @property
    def base_area(self):
        """The cell's base area, m² (the heat flux is normalised by it)."""
        return self.config.cell.base_area

    @property
    def moving_lid(self):
        """Whether the cell has a lid that moves with the base (and so works on the grains)."""
        return any(wall.pair == "grain_lid" and wall.moves_with_base for wall in self.walls)

    def energies(self):
        """(kinetic, gravitational potential, elastic) energy in J per replica (each shape (R,))
        at the current state."""
        s, r = self.state, self.replica_of
        kinetic = 0.5 * np.bincount(r, s.mass * np.einsum("ij,ij->i", s.velocity, s.velocity), self.replicas)
        if s.rotating:
            spin = s.angular_velocity
            kinetic = kinetic + 0.5 * np.bincount(r, s.inertia * np.einsum("ij,ij->i", spin, spin), self.replicas)
        potential = self.config.run.gravity * np.bincount(r, s.mass * s.position[:, 2], self.replicas)
        return kinetic, potential, self.stepper.elastic_energy

    def run(self, output=None, progress=None, resume=False):
        """Settle, measure, write ``output`` (default ``output.path``); returns the summary dict.

        With ``output.checkpoint_interval`` set, the complete state is checkpointed beside the
        output that often (simulated time: at the first step, or output frame, after each
        interval); ``output.extra`` viewer outputs get every frame too; ``resume=True`` continues from the last checkpoint and appends to the same
        file, ending in the state an uninterrupted run would reach. A fresh run replaces an
        existing run output (any other file is refused) and removes its checkpoint; a finished
        run removes its own. A checkpoint resumes only the file of its run (``run_id``).
        """
        from granflow.io.layout import output_layout, run_identity
        from granflow.io.run_outputs import NoOutputs, RunOutputs

        path = output or self.config.output.path
        plan = self._plan()
        writer = RunOutputs(self.config.output, self.registry) if self.stepper.writes_output else NoOutputs()
        self.run_id = run_identity(self)
        if resume:
            saved = resume_state(path, writer.record)
            self._restore(saved)
            writer.reopen(path, saved["frames"], saved["run_id"], output_layout(self))
        else:
            writer.open(path, output_layout(self))
            remove_checkpoint(path)
        bar = progress_bar(plan.settle_steps + plan.intervals * plan.interval_steps, progress)
        bar.update(self.step_count)
        try:
            if not resume:
                self.start_integrator()
                self.registry.call("granflow_run_start", simulation=self)
            while self.step_count < plan.settle_steps:
                steps = min(plan.settle_steps - self.step_count, plan.checkpoint_steps)
                self.advance(steps)
                bar.update(steps)
                self._checkpoint_if_due(path, writer, plan)
            if self.intervals_done is None:
                self._begin_measurement(writer)
            while self.intervals_done < plan.intervals and not self._stop_requested():
                records = self._measure_interval(plan.interval_steps)
                self.intervals_done += 1
                writer.write_frame(self._frame())
                for diagnostics, record in zip(self.diagnostics, records):
                    for diagnostic in diagnostics:
                        diagnostic.record(record)
                bar.update(plan.interval_steps)
                self._checkpoint_if_due(path, writer, plan)
            summary = self._summary(self.measure_start, self.energy_start)
            writer.write_summary(summary)
            remove_checkpoint(path)
            self.registry.call("granflow_run_end", simulation=self, summary=summary)
            return {name: variable.value for name, variable in summary.items()}
        finally:
            bar.close()
            writer.close()

    def _plan(self):
        """The RunPlan: run.settle and output.interval rounded to whole steps (the interval is at
        least one step and fits run.duration a whole number of times: ``resolve_time_step`` and
        the config's checks), checkpoints every output.checkpoint_interval rounded to steps."""
        run, dt = self.config.run, self.dt
        interval_steps = round(self.config.output.interval / dt)
        every = self.config.output.checkpoint_interval
        return RunPlan(settle_steps=round(run.settle / dt), interval_steps=interval_steps,
                       intervals=max(1, round(run.duration / (interval_steps * dt))),
                       checkpoint_steps=max(1, round(every / dt)) if every else 2**62)

    def _begin_measurement(self, writer):
        self.measure_start = self.step_count * self.dt
        self.energy_start = self.energies()
        self.base_work, self.dissipated = np.zeros(self.replicas), np.zeros(self.replicas)
        self.lid_work = np.zeros(self.replicas)
        self.losses = np.zeros_like(self.losses)
        self.base_log.drain()  # episodes that ended while settling are not measured
        for diagnostic in self._all_diagnostics():
            diagnostic.begin(self)
        writer.write_frame(self._frame())
        self.intervals_done = 0

    def _all_diagnostics(self):
        return [diagnostic for diagnostics in self.diagnostics for diagnostic in diagnostics]

    def _stop_requested(self):
        """Whether every replica has a diagnostic that has what it needs."""
        return self.intervals_done > 0 and all(any(diagnostic.should_stop() for diagnostic in diagnostics)
                                               for diagnostics in self.diagnostics)

    def _checkpoint_if_due(self, path, writer, plan):
        if self.step_count - self.checkpoint_step >= plan.checkpoint_steps:
            write_checkpoint(path, self._checkpoint_state(writer.frames))
            self.checkpoint_step = self.step_count

    def _checkpoint_state(self, frames):
        return {"run_id": self.run_id, "config": self.config.to_dict(), "frames": frames, "step_count": self.step_count,
                "position": self.state.coordinates.copy(), "velocity": self.state.rates.copy(),
                "integrator": self.integrator.history(),
                "stepper": self.stepper.checkpoint(), "base_log": self.base_log.checkpoint(),
                "accumulators": (self.base_work.copy(), self.dissipated.copy(), self.measure_start, self.energy_start,
                                 self.intervals_done, self.losses.copy(), self.lid_work.copy()),
                "diagnostics": [diagnostic.checkpoint() for diagnostic in self._all_diagnostics()]}

    def _restore(self, saved):
        difference = first_difference(without_neutral_settings(saved["config"]),
                                      without_neutral_settings(self.config.to_dict()))
        if difference is not None:
            raise ConfigError(difference, "differs from the run being resumed (its checkpoint has another value)")
        if saved["run_id"] != self.run_id:
            raise InputError("the checkpoint was written by another granflow version, backend or time step than "
                             "this run's")
        self.step_count = self.checkpoint_step = saved["step_count"]
        self.state.coordinates[:] = saved["position"]
        self.state.rates[:] = saved["velocity"]
        self.state.t = self.step_count * self.dt
        self.integrator.restore(saved["integrator"])
        self.stepper.restore(saved["stepper"])
        self.base_log.restore(saved["base_log"])
        (self.base_work, self.dissipated, self.measure_start, self.energy_start, self.intervals_done,
         self.losses, self.lid_work) = saved["accumulators"]
        if self.intervals_done is not None:
            for diagnostic, state in zip(self._all_diagnostics(), saved["diagnostics"]):
                diagnostic.begin(self)
                diagnostic.restore(state)

    def _measure_interval(self, steps):
        """Advance one output interval; one IntervalRecord per replica (its grains numbered 0..N−1)."""
        start, work, dissipated = self.step_count * self.dt, self.base_work.copy(), self.dissipated.copy()
        lid_work, losses = self.lid_work.copy(), self.losses.copy()
        self.advance(steps)
        if not (np.isfinite(self.state.position).all() and np.isfinite(self.state.velocity).all()):
            self.fail("a position or velocity is not finite")
        end, s = self.step_count * self.dt, self.state
        work, dissipated, lid_work = self.base_work - work, self.dissipated - dissipated, self.lid_work - lid_work
        losses = self.losses - losses
        energy, episodes = sum(self.energies()), self.base_log.drain()
        replica_of_episode = self.replica_of[episodes["grain"]]
        records = []
        for r, grains in ((replica.index, replica.grains) for replica in self.replica_list):
            own = {name: values[replica_of_episode == r] for name, values in episodes.items()}
            own["grain"] = own["grain"] - grains.start
            state = ParticleState(s.position[grains], s.velocity[grains], s.radius[grains], s.mass[grains], end,
                                  s.angular_velocity[grains], None if s.inertia is None else s.inertia[grains],
                                  s.species[grains])
            records.append(IntervalRecord(start, end, float(work[r]), float(dissipated[r]), float(energy[r]), steps,
                                          own, state, float(lid_work[r]), losses[r].copy()))
        return records

    def start_integrator(self):
        """Evaluate the forces once at the current state and prepare the integrator (what
        ``run`` does first; call it before ``advance`` when stepping by hand)."""
        self.integrator.start(self.state.coordinates, self.state.rates, self.step_count * self.dt, self.dt,
                              self.stepper.accelerations)

    def advance(self, steps):
        """Advance the state ``steps`` time steps with the run's backend (no output written)."""
        self.stepper.advance(steps)

    def fail_overlap(self, ratio, where):
        """Stop the run: an overlap of ``ratio`` radii between ``where`` exceeds the bound."""
        self.fail(f"overlap of {ratio:.3g} radii between {where} exceeds run.max_overlap = {self.config.run.max_overlap:g}")

    def fail(self, what):
        """Stop the run with a NumericalError naming the step, the time and a smaller dt."""
        t = self.step_count * self.dt
        raise NumericalError(f"numerical guard at step {self.step_count} (t = {t:.6g} s): {what}; "
                             f"reduce run.dt (now {self.dt:.3g} s; try {self.dt / 4:.3g} s)")

    def _frame(self):
        kinetic, potential, elastic = self.energies()
        position, image = self.config.cell.wrap(self.state.position)
        frame = {"time": self.step_count * self.dt, "position": position, "velocity": self.state.velocity,
                 "base_position": self.stepper.base_position, "base_velocity": self.stepper.base_velocity,
                 "kinetic_energy": kinetic, "potential_energy": potential, "elastic_energy": elastic,
                 "base_work": self.base_work, "dissipated_energy": self.dissipated}
        if self.state.rotating:
            frame["angular_velocity"] = self.state.angular_velocity
        if image is not None:
            frame["image"] = image
        if self.moving_lid:
            frame["lid_work"] = self.lid_work
        return frame

    def _summary(self, measure_start, energy_start):
        """The summary variables: the run's shared figures, then each replica's energy balance
        and diagnostics' results; with several replicas, combined over them with their spread."""
        from granflow.diagnostics.replicas import combine_replicas

        duration = self.step_count * self.dt - measure_start
        summary = {
            MEASUREMENT_TIME.name: MEASUREMENT_TIME.variable(duration),
            TIME_STEP.name: TIME_STEP.variable(self.dt),
            "neighbour_list_builds": Variable(self.stepper.neighbour_builds, "1", "neighbour-list rebuilds"),
            "replicas": Variable(self.replicas, "1", "independent replicas of the bed in the run"),
        }
        for name, (value, units, long_name) in self.driver.summary().items():
            summary[name] = Variable(value, units, long_name)
        change = sum(self.energies()) - sum(energy_start)
        measured = self.stepper.measures_dissipation  # else inferred from the balance: no residual, no split
        dissipated = self.dissipated if measured else np.full(self.replicas, np.nan)
        balances = [balance_variables(float(self.base_work[r]), float(dissipated[r]), change[r], duration,
                                      self.base_area, float(self.lid_work[r]) if self.moving_lid else None,
                                      has_base="grain_base" in self.config.pair_types)
                    for r in range(self.replicas)]
        for balance, losses in zip(balances, self.losses if measured else np.full_like(self.losses, np.nan)):
            balance.update(dissipation_variables(losses, self._mechanisms()))
        warn_if_unbalanced([balance["energy_balance_residual"].value for balance in balances])
        results = [[diagnostic.results() for diagnostic in diagnostics] for diagnostics in self.diagnostics]
        if self.replicas == 1:
            summary.update(balances[0])
            for result in results[0]:
                summary.update(result)
            return summary
        summary.update(combine_replicas(balances))
        for k, diagnostic in enumerate(self.diagnostics[0]):
            summary.update(type(diagnostic).combine([replica[k] for replica in results]))
        return summary

    def _mechanisms(self):
        """Per pair type, the ways its contacts dissipate (normal damping; friction and rolling
        resistance where some of its species pairs have those sub-models)."""
        return {pair: ("normal",) + tuple(kind for kind in ("tangential", "rolling")
                                          if any(getattr(contact.friction, kind) is not None
                                                 for contact in models.contacts))
                for pair, models in self.config.pair_models.items() if pair in self.config.pair_types}

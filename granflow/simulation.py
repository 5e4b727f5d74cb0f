"""The run loop: a config composed into a state, a force kernel, an integrator and a writer."""
import math
import sys

import attrs
import numpy as np

from granflow.errors import ConfigError, NumericalError
from granflow.geometry import NeighbourList, insert_grains
from granflow.io.checkpoint import first_difference, read_checkpoint, write_checkpoint
from granflow.kernels import make_stepper
from granflow.kernels.base_contacts import BaseContactLog
from granflow.kernels.numpy_forces import ContactForces, PairLaw
from granflow.state import ParticleState
from granflow.timestep import resolve_time_step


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
    in it (see ``granflow.kernels.base_contacts``); ``state`` the ParticleState at its end.
    """

    start: float
    end: float
    base_work: float
    dissipated: float
    energy: float
    steps: int
    episodes: dict
    state: object


class Simulation:
    """A run of one config. Build it, optionally adjust ``state`` (positions and velocities),
    then call ``run()``.

    The run loop, per time step (``advance`` → ``NumpyStepper.advance``; the compiled
    ``NumbaStepper`` fuses the same steps, in the same order, into one kernel call per chunk of steps)::

        integrator.step(x, v, t, dt, forces)      # forces(x, v, t): neighbour list (rebuilt when a
                                                  #   grain moved > skin/2), grain–grain, side-wall and
                                                  #   base contacts, gravity -> accelerations
        t = step * dt
        base_work  += Σ_i F_base,i · u_b(t) · dt  # exact work of the base, from the same forces
        dissipated += P_damping(t) · dt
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
        self.diagnostics = [attrs.evolve(d) for d in config.diagnostics]
        self.rng = np.random.default_rng(config.run.seed)
        grains = config.grains
        radius = np.full(grains.count, grains.radius)
        position = insert_grains(grains.count, grains.radius, config.cell.radius, self.driver.stroke,
                                 grains.packing, self.rng)
        velocity = self.rng.normal(scale=grains.initial_speed / math.sqrt(3.0), size=(grains.count, 3))
        self.state = ParticleState(position, velocity, radius, np.full(grains.count, grains.mass))
        self.forces = ContactForces(
            radius=self.state.radius, mass=self.state.mass,
            grain_grain=PairLaw.of(config.contacts["grain_grain"].law),
            grain_wall=PairLaw.of(config.contacts["grain_wall"].law),
            grain_base=PairLaw.of(config.contacts["grain_base"].law),
            driver=self.driver, cell_radius=config.cell.radius, side_wall=config.cell.side_wall,
            base=config.cell.base, gravity=config.run.gravity,
            neighbours=NeighbourList(2.0 * grains.radius, config.run.skin * grains.radius))
        self.step_count = 0
        self.checkpoint_step = 0
        self.intervals_done = None  # None while settling, then output intervals measured
        self.measure_start = 0.0
        self.energy_start = None
        self.base_work = 0.0
        self.dissipated = 0.0
        self.base_log = BaseContactLog(grains.count, self.dt)
        self.backend, self.stepper = make_stepper(self)

    @property
    def base_area(self):
        """π R², m² (the base area the heat flux is normalised by)."""
        return math.pi * self.config.cell.radius**2

    def energies(self):
        """(kinetic, gravitational potential, elastic) energy in J at the current state."""
        s = self.state
        return s.kinetic_energy(), s.potential_energy(self.config.run.gravity), self.stepper.elastic_energy

    def run(self, output=None, progress=None, resume=False):
        """Settle, measure, write ``output`` (default ``output.path``); returns the summary dict.

        With ``output.checkpoint_interval`` set, the complete state is checkpointed beside the
        output that often (simulated time); ``resume=True`` continues from the last checkpoint
        and appends to the same file, ending in the state an uninterrupted run would reach.
        """
        from granflow.io.layout import output_layout

        path = output or self.config.output.path
        run, plan = self.config.run, self._plan()
        writer = self.registry.get("writer", self.config.output.format)()
        if resume:
            saved = read_checkpoint(path)
            self._restore(saved)
            writer.reopen(path, saved["frames"])
        else:
            writer.open(path, output_layout(self))
        bar = _progress_bar(plan.settle_steps + plan.intervals * plan.interval_steps, progress)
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
                record = self._measure_interval(plan.interval_steps)
                self.intervals_done += 1
                writer.write_frame(self._frame())
                for diagnostic in self.diagnostics:
                    diagnostic.record(record)
                bar.update(plan.interval_steps)
                self._checkpoint_if_due(path, writer, plan)
            summary = self._summary(self.measure_start, self.energy_start)
            writer.write_summary(summary)
            self.registry.call("granflow_run_end", simulation=self, summary=summary)
            return {name: variable.value for name, variable in summary.items()}
        finally:
            bar.close()
            writer.close()

    def _plan(self):
        run, dt = self.config.run, self.dt
        interval_steps = max(1, round(self.config.output.interval / dt))
        every = self.config.output.checkpoint_interval
        return RunPlan(settle_steps=round(run.settle / dt), interval_steps=interval_steps,
                       intervals=max(1, round(run.duration / (interval_steps * dt))),
                       checkpoint_steps=max(1, round(every / dt)) if every else 2**62)

    def _begin_measurement(self, writer):
        self.measure_start = self.step_count * self.dt
        self.energy_start = self.energies()
        self.base_work = self.dissipated = 0.0
        self.base_log.drain()  # episodes that ended while settling are not measured
        for diagnostic in self.diagnostics:
            diagnostic.begin(self)
        writer.write_frame(self._frame())
        self.intervals_done = 0

    def _stop_requested(self):
        return self.intervals_done > 0 and any(diagnostic.should_stop() for diagnostic in self.diagnostics)

    def _checkpoint_if_due(self, path, writer, plan):
        if self.step_count - self.checkpoint_step >= plan.checkpoint_steps:
            write_checkpoint(path, self._checkpoint_state(writer.frames))
            self.checkpoint_step = self.step_count

    def _checkpoint_state(self, frames):
        return {"config": self.config.to_dict(), "frames": frames, "step_count": self.step_count,
                "position": self.state.position.copy(), "velocity": self.state.velocity.copy(),
                "integrator": self.integrator.history(), "rng": self.rng.bit_generator.state,
                "stepper": self.stepper.checkpoint(), "base_log": self.base_log.checkpoint(),
                "accumulators": (self.base_work, self.dissipated, self.measure_start, self.energy_start,
                                 self.intervals_done),
                "diagnostics": [diagnostic.checkpoint() for diagnostic in self.diagnostics]}

    def _restore(self, saved):
        difference = first_difference(_without_output_path(saved["config"]), _without_output_path(self.config.to_dict()))
        if difference is not None:
            raise ConfigError(difference, "differs from the run being resumed (its checkpoint has another value)")
        self.step_count = self.checkpoint_step = saved["step_count"]
        self.state.position[:] = saved["position"]
        self.state.velocity[:] = saved["velocity"]
        self.state.t = self.step_count * self.dt
        self.integrator.restore(saved["integrator"])
        self.rng.bit_generator.state = saved["rng"]
        self.stepper.restore(saved["stepper"])
        self.base_log.restore(saved["base_log"])
        self.base_work, self.dissipated, self.measure_start, self.energy_start, self.intervals_done = \
            saved["accumulators"]
        if self.intervals_done is not None:
            for diagnostic, state in zip(self.diagnostics, saved["diagnostics"]):
                diagnostic.begin(self)
                diagnostic.restore(state)

    def _measure_interval(self, steps):
        start, work, dissipated = self.step_count * self.dt, self.base_work, self.dissipated
        self.advance(steps)
        if not (np.isfinite(self.state.position).all() and np.isfinite(self.state.velocity).all()):
            self.fail("a position or velocity is not finite")
        return IntervalRecord(start, self.step_count * self.dt, self.base_work - work,
                              self.dissipated - dissipated, sum(self.energies()), steps, self.base_log.drain(),
                              self.state)

    def start_integrator(self):
        """Evaluate the forces once at the current state and prepare the integrator (what
        ``run`` does first; call it before ``advance`` when stepping by hand)."""
        self.integrator.start(self.state.position, self.state.velocity, self.step_count * self.dt, self.dt,
                              self.forces)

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
        return {"time": self.step_count * self.dt, "position": self.state.position, "velocity": self.state.velocity,
                "base_position": self.stepper.base_position, "base_velocity": self.stepper.base_velocity,
                "kinetic_energy": kinetic, "potential_energy": potential, "elastic_energy": elastic,
                "base_work": self.base_work, "dissipated_energy": self.dissipated}

    def _summary(self, measure_start, energy_start):
        from granflow.diagnostics import Variable

        duration = self.step_count * self.dt - measure_start
        change = sum(self.energies()) - sum(energy_start)
        imbalance = self.base_work - self.dissipated - change
        summary = {
            "measurement_time": Variable(duration, "s", "length of the measurement window"),
            "time_step": Variable(self.dt, "s", "time step"),
            "total_base_work": Variable(self.base_work, "J", "work done by the base on the grains"),
            "total_dissipated_energy": Variable(self.dissipated, "J", "energy dissipated in all contacts"),
            "energy_change": Variable(change, "J", "change of kinetic, potential and elastic energy"),
            "energy_balance_residual": Variable(
                imbalance / self.base_work if self.base_work else float("nan"), "1",
                "(base work - dissipation - energy change) / base work"),
            "mean_base_power_per_area": Variable(
                self.base_work / duration / self.base_area, "W m-2",
                "mean power injected by the base per unit base area (exact work / time / area)"),
            "neighbour_list_builds": Variable(self.stepper.neighbour_builds, "1", "neighbour-list rebuilds"),
        }
        for name, (value, units, long_name) in self.driver.summary().items():
            summary[name] = Variable(value, units, long_name)
        for diagnostic in self.diagnostics:
            summary.update(diagnostic.results())
        return summary


def _without_output_path(config_dict):
    """A resolved config minus ``output.path`` (a resumed run may be pointed at its file by -o)."""
    return {**config_dict, "output": {k: v for k, v in config_dict["output"].items() if k != "path"}}


def _progress_bar(total, progress):
    """A tqdm bar on a terminal (``progress=None``: when stderr is a TTY), else a no-op."""
    from tqdm import tqdm

    enabled = sys.stderr.isatty() if progress is None else progress
    return tqdm(total=total, disable=not enabled, unit="step", unit_scale=True, smoothing=0.1, mininterval=0.5)

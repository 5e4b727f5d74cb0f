"""The diagnostic component: observes a run and produces summary variables; never changes it.

A diagnostic is an attrs class whose fields are its YAML parameters; the simulation makes a
fresh copy for each run. It is told when the measurement starts (``begin``), receives every
output interval's record (``record``: the interval's accumulators and the base-contact episodes
the kernel logged in it), and returns its results as ``Variable`` objects (``results``).
Diagnostics see per-interval data only; per-step work stays inside the kernel's accumulators.

Two class-level declarations serve parameter sweeps (``granflow sweep``), which ask the
diagnostics a run config names rather than knowing any by name: ``summary_columns()``, the scalar
results that become columns of the sweep's summary (one row per point), and ``timing_options()``,
the parameters a sweep's ``timing`` rules set per point from its base period.
"""
import copy
from typing import ClassVar

import attrs
import numpy as np

from granflow.diagnostics.replicas import combine_replicas


@attrs.frozen
class TimingOption:
    """A diagnostic parameter that a sweep sets per point from one of its ``timing`` rules: the
    YAML key ``parameter`` gets the rule ``rule`` (a key of the sweep file's ``timing`` section:
    duration, measure, settle or interval) at the point's base period T, in base periods if
    ``in_periods`` (a number of cycles), else in s."""

    rule: str
    parameter: str
    in_periods: bool = True


class Diagnostic:
    """Base class of diagnostics."""

    name: ClassVar[str]
    needs_base: ClassVar[bool] = False
    """Whether it observes the base (its work, its episodes, its area): a config whose cell has
    no base may not name it."""
    needs_episode_details: ClassVar[bool] = False
    """Whether it reads more of a grain–base contact episode than its grain (its times,
    velocities, work): ``run.backend: lammps``, which logs only which grain an episode was, may
    not run it."""

    @classmethod
    def summary_columns(cls):
        """The ``granflow.variable.Column``s of the scalar results a sweep tabulates, one row per
        point (a subset of the names ``results()`` returns); by default none."""
        return ()

    @classmethod
    def timing_options(cls):
        """The ``TimingOption``s a sweep's timing rules set; by default none."""
        return ()

    def begin(self, simulation):
        """Called when the measurement window starts (after settling)."""

    def record(self, interval):
        """Called with each output interval's ``IntervalRecord`` during the measurement."""

    def should_stop(self):
        """Whether the measurement has what it needs and the run may end early."""
        return False

    def results(self):
        """A dict of name -> Variable, written as summary variables at the end of the run."""
        return {}

    @classmethod
    def combine(cls, results):
        """One summary from the ``results()`` of this diagnostic in each replica (a list of
        dicts); by default ``granflow.diagnostics.replicas.combine_replicas``."""
        return combine_replicas(results)

    def checkpoint(self):
        """The diagnostic's accumulated state (its non-parameter attrs fields; for checkpoints)."""
        return {f.name: copy.deepcopy(getattr(self, f.name)) for f in attrs.fields(type(self))
                if not f.init and f.name != "_simulation"}

    def restore(self, state):
        """Reload a state from ``checkpoint()`` (after ``begin``)."""
        for name, value in state.items():
            setattr(self, name, value)


def own_grains(diagnostic, simulation):
    """The slice of the state's grains that ``diagnostic``'s replica holds (all of them when the
    simulation has no replica list, e.g. a constructed one)."""
    for replica, diagnostics in zip(getattr(simulation, "replica_list", ()), getattr(simulation, "diagnostics", ())):
        if any(other is diagnostic for other in diagnostics):
            return replica.grains
    return slice(None)


def own_open_episodes(diagnostic, simulation):
    """The grain–base episodes still open at the simulation's current time among the grains of
    ``diagnostic``'s replica, as if they ended then (``BaseContactLog.open_episodes``), with grain
    indices counted within the replica, as its interval records give them."""
    s = simulation
    opened = s.base_log.open_episodes(s.step_count * s.dt, s.state.velocity, s.stepper.base_velocity,
                                      s.state.angular_velocity)
    grains = np.asarray(opened["grain"])
    start, stop, _ = own_grains(diagnostic, s).indices(len(s.base_log.touching))
    own = (grains >= start) & (grains < stop)
    chosen = {name: np.asarray(values)[own] for name, values in opened.items()}
    chosen["grain"] = chosen["grain"] - start
    return chosen

"""Heat-flux estimators (issue 18): the forms a reader of Sheikh, Manzoor & Ali (2015) could have
taken for "the heat flux", side by side in one run, each with its standard error.

Every estimator is a power per unit base area (W m⁻²): a sum of energies (J) over the
measurement, divided by its duration and the base area π R². Frame: the lab frame for all (the
base moves, the velocities are the grains' own, not relative to the base). Per output interval::

    gross_heat_flux
        W_base = Σ F_z u_b dt, the exact work of the base on the grains; no lid: the ``heat_flux``
        diagnostic's mean_heat_flux (its estimate, taken from a ``HeatFlux`` held inside).
    net_heat_flux
        W_base − D_gb: minus the energy dissipated inside grain–base contacts by every mechanism
        (normal damping, tangential friction, rolling resistance: the run's dissipation split),
        what the bed keeps of the base's work; no lid.
    boundary_heat_flux
        W_base + W_lid: with the work of a lid that moves with the base (= gross without one).
    boundary_net_heat_flux
        W_base + W_lid − D_gb − D_gl: the same net of the dissipation in the contacts of the
        moving boundaries (a fixed lid is a wall: then D_gl is the bed's, and this is the net flux).

and over the grain–base *interactions* (the episodes grouped exactly as ``collision_typing``
groups them, ``granflow.diagnostics.collisions``: first contact to last separation; grain–lid
contacts are never counted), each interaction counted in the output interval its last episode
ended in; m the grain's mass, I its moment of inertia, v its velocity (3 components), ω its spin::

    collision_heat_flux                   Σ ½ m (|v_out|² − |v_in|²), v_in at first contact, v_out
                                          at last separation: translational kinetic energy gained
    collision_heat_flux_first_episode     the same over each interaction's first episode only
    collision_lift_flux                   Σ m g (z_b(t_out) − z_b(t_in)): the work done against
                                          gravity from first contact to last separation (the grain
                                          touches the base at both ends, so its rise is the base's,
                                          from the driver's motion)
    collision_heat_flux_without_gravity   collision_heat_flux + collision_lift_flux: the kinetic gain
                                          with gravity's work over the interaction left out
    collision_spin_flux                   Σ ½ I (|ω_out|² − |ω_in|²): rotational energy gained (0
                                          for grains that do not rotate)
    collision_heat_flux_with_spin         collision_heat_flux + collision_spin_flux

Why they differ: over an interaction, kinetic gain = W_base − D_gb − m g Δz + (work of the
grain's other contacts meanwhile) − (tangential spring energy left); so for short, isolated
contacts ½ m (v_out² − v_in²) is the base's work minus the contact's dissipation, and
collision_heat_flux_without_gravity + collision_spin_flux is net_heat_flux up to the other
contacts' work, the episodes cut by the start of the measurement and the step's rounding.
``collision_minus_net_heat_flux`` is that difference, interval by interval, with its own error.

Standard errors. The fluxes whose energy balance is known (net, boundary, boundary net) take the
``heat_flux`` method: the flux is a dissipation rate plus the bounded term ΔE/(T A); block
averaging (``granflow.diagnostics.blocking``) of the per-interval dissipation part, with
√2 std(E)/(T A) in quadrature. A collision estimator X is the net flux plus its difference from
it, interval by interval, and that difference is not anticorrelated the way the work is: its
error is the net flux's plus the block-averaged error of X − net (a sum, not in quadrature: an
upper bound whatever their correlation; block averaging X directly finds no plateau and is
2–5 times larger). The lift and spin terms and ``collision_minus_net_heat_flux`` are block
averaged directly. ``flux_estimators_converged`` says, per estimator, whether the block means
decorrelated. With ``run.replicas``, ``combine`` adds ``*_replica_stderr``, the scatter between
replicas over √R (the sharper error: the single-run errors are conservative, as ``heat_flux``'s
are).

Memory. The grouping is a ``CollisionTyping`` held inside, fed the episodes of each interval;
every interaction it closes is folded at once into per-interval sums and dropped (its
``_closed`` list is emptied: this module reaches into that class's grouping state), so a run
keeps O(intervals) however many episodes it has.
"""
import copy
import math
import types

import attrs
import numpy as np

from granflow.config.fields import number
from granflow.config.schema import PAIR_TYPES
from granflow.diagnostics.base import Diagnostic, own_grains, own_open_episodes
from granflow.diagnostics.blocking import block_average
from granflow.diagnostics.collisions import CollisionTyping
from granflow.diagnostics.flux_estimator_columns import (LONG_NAMES, ATTRIBUTES, COLLISION_ESTIMATORS, COLUMNS,
                                                        CONVERGED, DIFFERENCE, DISSIPATION, EPISODE_COLUMNS,
                                                        ESTIMATOR_DIM, ESTIMATORS, INTERACTIONS, PER_INTERVAL, TERMS)
from granflow.diagnostics.heat_flux import HeatFlux
from granflow.kernels.numpy_friction import MECHANISMS
from granflow.variable import Variable

@attrs.define
class FluxEstimators(Diagnostic):
    """The heat-flux estimators of the module docstring, each with its standard error."""

    name = "flux_estimators"
    needs_base = True
    needs_episode_details = True
    disturbance: float = number(0.02, minimum=0, exclusive_minimum=True,
                                doc="velocity mismatch (m/s) that marks a flight as disturbed (as collision_typing)")
    _area: float = attrs.field(default=0.0, init=False)
    _gravity: float = attrs.field(default=0.0, init=False)
    _moving_lid: bool = attrs.field(default=False, init=False)
    _grains: object = attrs.field(default=None, init=False)
    _mass: object = attrs.field(default=None, init=False)
    _inertia: object = attrs.field(default=None, init=False)
    _series: dict = attrs.field(factory=dict, init=False)
    _sums: dict = attrs.field(factory=dict, init=False)
    _interactions: int = attrs.field(default=0, init=False)
    _finished: bool = attrs.field(default=False, init=False)
    _typing: object = attrs.field(default=None, init=False)
    _gross: object = attrs.field(default=None, init=False)
    _simulation: object = attrs.field(default=None, init=False)

    @classmethod
    def summary_columns(cls):
        return (*COLUMNS, INTERACTIONS)

    def begin(self, simulation):
        self._simulation = simulation
        self._area = simulation.base_area
        self._gravity = simulation.config.run.gravity
        self._moving_lid = bool(getattr(simulation, "moving_lid", False))
        self._grains = own_grains(self, simulation)
        state = simulation.state
        self._mass = np.asarray(state.mass)[self._grains]
        inertia = getattr(state, "inertia", None)
        self._inertia = np.zeros_like(self._mass) if inertia is None else np.asarray(inertia)[self._grains]
        self._series = {key: [] for key in ("duration", "work", "lid_work", "dissipated", "base_loss", "lid_loss",
                                            "energy", "losses")}
        self._sums = {key: np.zeros(0) for key in TERMS}
        self._typing = CollisionTyping(disturbance=self.disturbance)
        self._typing.begin(simulation)
        self._gross = HeatFlux()
        self._gross.begin(simulation)

    def record(self, interval):
        series, k = self._series, len(self._series["duration"])
        losses = np.full((len(PAIR_TYPES), 1), math.nan) if interval.losses is None else np.asarray(interval.losses)
        for key, value in (("duration", interval.end - interval.start), ("work", interval.base_work),
                           ("lid_work", interval.lid_work), ("dissipated", interval.dissipated),
                           ("base_loss", losses[PAIR_TYPES.index("grain_base")].sum()),
                           ("lid_loss", losses[PAIR_TYPES.index("grain_lid")].sum()), ("energy", interval.energy)):
            series[key].append(float(value))
        split = np.full((len(PAIR_TYPES), len(MECHANISMS)), math.nan) if interval.losses is None else losses
        series["losses"].append(split.tolist())
        self._sums = {key: np.append(values, 0.0) for key, values in self._sums.items()}
        self._add_episodes(interval.episodes, k)
        self._gross.record(interval)

    def _add_episodes(self, episodes, interval):
        """Group the episodes (tagged with the interval they ended in) as collision_typing does,
        and fold every interaction that closed into the per-interval sums (so that memory stays
        bounded however many episodes a run has: a bed resting on a 20 kHz base has one per
        grain and cycle)."""
        tagged = {name: np.asarray(episodes[name]).tolist() for name in EPISODE_COLUMNS}  # lists: quick to index
        tagged["interval"] = [interval] * len(tagged["grain"])
        self._typing.record(types.SimpleNamespace(episodes=tagged))
        self._fold(self._typing._closed)  # collision_typing's grouping: its closed interactions
        self._typing._closed.clear()

    def _fold(self, groups):
        """Add the interactions ``groups`` (lists of episodes) to the per-interval sums."""
        terms = self.interaction_terms(groups)
        for key in TERMS:
            np.add.at(self._sums[key], terms["interval"], terms[key])
        self._interactions += len(groups)

    def interaction_terms(self, groups):
        """Per interaction of ``groups`` (lists of episodes, each tagged with its ``interval``),
        arrays: the interval its last episode ended in and the energies (J) of the module
        docstring, ``TERMS``: kinetic, first_episode, lift, spin."""
        if not groups:
            return {key: np.zeros(0, dtype=int if key == "interval" else float) for key in ("interval", *TERMS)}
        velocity = {when: (f"grain_velocity_x_{when}", f"grain_velocity_y_{when}", f"grain_velocity_{when}")
                    for when in ("in", "out")}
        spin = {when: tuple(f"grain_spin_{axis}_{when}" for axis in "xyz") for when in ("in", "out")}
        columns = [(0, name) for name in ("grain", "start", *velocity["in"], *velocity["out"], *spin["in"])]
        columns += [(-1, name) for name in ("end", "interval", *velocity["out"], *spin["out"])]
        table = np.array([[group[which][name] for which, name in columns] for group in groups], dtype=float)
        index = {column: k for k, column in enumerate(columns)}

        def square(which, names):
            return sum(table[:, index[which, name]] ** 2 for name in names)

        first_in = square(0, velocity["in"])
        grain = table[:, index[0, "grain"]].astype(int)
        mass, inertia = self._mass[grain], self._inertia[grain]
        first, last = {"start": table[:, index[0, "start"]]}, {"end": table[:, index[-1, "end"]]}
        last["interval"] = table[:, index[-1, "interval"]]

        driver = self._simulation.driver
        rise = np.asarray(driver.motion(last["end"])[0]) - np.asarray(driver.motion(first["start"])[0])
        return {"interval": last["interval"].astype(int),
                "kinetic": 0.5 * mass * (square(-1, velocity["out"]) - first_in),
                "first_episode": 0.5 * mass * (square(0, velocity["out"]) - first_in),
                "lift": mass * self._gravity * rise,
                "spin": 0.5 * inertia * (square(-1, spin["out"]) - square(0, spin["in"]))}

    def series(self):
        """{estimator name: per-interval values, W m⁻²} (with ``DIFFERENCE``), from the
        interactions closed so far (all of them once ``results`` has run)."""
        s = {key: np.array(values) for key, values in self._series.items()}
        scale = 1.0 / (s["duration"] * self._area) if s["duration"].size else np.zeros(0)
        lid_loss = s["lid_loss"] if self._moving_lid else 0.0
        out = {"gross_heat_flux": s["work"] * scale, "net_heat_flux": (s["work"] - s["base_loss"]) * scale,
               "boundary_heat_flux": (s["work"] + s["lid_work"]) * scale,
               "boundary_net_heat_flux": (s["work"] + s["lid_work"] - s["base_loss"] - lid_loss) * scale}
        sums = {key: values * scale for key, values in self._sums.items()}
        out.update(collision_heat_flux=sums["kinetic"], collision_heat_flux_first_episode=sums["first_episode"],
                   collision_lift_flux=sums["lift"], collision_heat_flux_without_gravity=sums["kinetic"] + sums["lift"],
                   collision_spin_flux=sums["spin"], collision_heat_flux_with_spin=sums["kinetic"] + sums["spin"])
        out[DIFFERENCE] = out["collision_heat_flux"] - out["net_heat_flux"]
        return out

    def dissipation(self):
        """{``DISSIPATION`` name: BlockEstimate of its per-interval rate, W m⁻²}."""
        losses = np.array(self._series["losses"]).reshape(-1, len(PAIR_TYPES), len(MECHANISMS))
        rate = losses / (np.array(self._series["duration"]) * self._area)[:, None, None]
        return {name: block_average(rate[:, PAIR_TYPES.index(pair), MECHANISMS.index(mechanism)])
                for name, (pair, mechanism) in DISSIPATION.items()}

    def _balance_parts(self):
        """{balance estimator: its per-interval dissipation part, W m⁻²} (flux = part + ΔE/(T A))."""
        s = {key: np.array(values) for key, values in self._series.items()}
        scale = 1.0 / (s["duration"] * self._area)
        lid_loss = s["lid_loss"] if self._moving_lid else 0.0
        return {"net_heat_flux": (s["dissipated"] - s["base_loss"] - s["lid_work"]) * scale,
                "boundary_heat_flux": s["dissipated"] * scale,
                "boundary_net_heat_flux": (s["dissipated"] - s["base_loss"] - lid_loss) * scale}

    def estimates(self, values=None):
        """{name: BlockEstimate} of every estimator and ``DIFFERENCE`` (see the module
        docstring); ``values``: the ``series()`` if already computed."""
        values = self.series() if values is None else values
        if not values["net_heat_flux"].size:
            return {name: block_average(series) for name, series in values.items()}
        elapsed, energy = float(np.sum(self._series["duration"])), self._series["energy"]
        bounded = math.sqrt(2.0) * np.std(energy) / (elapsed * self._area)
        found = {}
        for name, part in self._balance_parts().items():
            blocks = block_average(part)
            found[name] = attrs.evolve(blocks, mean=float(np.mean(values[name])),
                                       stderr=math.hypot(blocks.stderr, bounded))
        found["gross_heat_flux"] = attrs.evolve(self._gross.estimate(), mean=float(np.mean(values["gross_heat_flux"])))
        net = found["net_heat_flux"]
        for name in (*COLLISION_ESTIMATORS, DIFFERENCE):
            if name in ("collision_lift_flux", "collision_spin_flux", DIFFERENCE):
                found[name] = block_average(values[name])
                continue
            difference = block_average(values[name] - values["net_heat_flux"])  # X = net + (X - net)
            found[name] = attrs.evolve(difference, mean=float(np.mean(values[name])),
                                       stderr=net.stderr + difference.stderr, converged=net.converged and
                                       difference.converged)
        return {name: found[name] for name in (*ESTIMATORS, DIFFERENCE)}

    def _close_open_episodes(self):
        """Hand the grains still touching the base at the end (this replica's) to the grouping."""
        self._add_episodes(own_open_episodes(self, self._simulation), max(0, len(self._series["duration"]) - 1))
        self._fold(list(self._typing._open.values()))  # the last interaction of every grain
        self._typing._open.clear()

    def results(self):
        if not self._finished:  # the interactions still open at the end count once
            self._close_open_episodes()
            self._finished = True
        series = self.series()
        estimates = self.estimates(series)
        variables = {}
        for name, estimate in estimates.items():
            variables[name] = Variable(estimate.mean, "W m-2", LONG_NAMES[name], (), ATTRIBUTES[name])
            variables[f"{name}_stderr"] = Variable(estimate.stderr, "W m-2", f"standard error of {name}")
        for name, estimate in self.dissipation().items():
            variables[name] = Variable(estimate.mean, "W m-2", LONG_NAMES[name])
            variables[f"{name}_stderr"] = Variable(estimate.stderr, "W m-2", f"standard error of {name}")
        for name in PER_INTERVAL:
            variables[f"{name}_per_interval"] = Variable(series[name], "W m-2", f"{LONG_NAMES[name]} (per output "
                                                         "interval)", ("interval",), ATTRIBUTES[name])
        variables[CONVERGED] = Variable(np.array([int(estimate.converged) for estimate in estimates.values()],
                                                 dtype=np.int32), "1", "1 if the block means behind each estimator's "
                                        "standard error decorrelated, else 0", (ESTIMATOR_DIM,),
                                        {ESTIMATOR_DIM: " ".join(estimates)})
        variables[INTERACTIONS.name] = INTERACTIONS.variable(self._interactions)
        return variables

    @classmethod
    def combine(cls, results):
        """As ``Diagnostic.combine``, with each estimator's error of the replica mean:
        ``NAME_stderr`` = √(Σ se_r²)/R from the replicas' own errors and
        ``NAME_replica_stderr`` = spread/√R from their scatter."""
        combined = super().combine(results)
        for name in [*ESTIMATORS, DIFFERENCE, *DISSIPATION]:
            errors = np.array([result[f"{name}_stderr"].value for result in results], dtype=float)
            combined[f"{name}_stderr"] = Variable(float(np.sqrt(np.sum(errors**2)) / len(errors)), "W m-2",
                                                  f"standard error of {name} (the replicas' errors combined)")
            combined[f"{name}_replica_stderr"] = Variable(
                float(combined[f"{name}_spread"].value / np.sqrt(len(errors))), "W m-2",
                f"standard error of {name} from the scatter between replicas (spread / sqrt(R))")
        return combined

    def checkpoint(self):
        """The accumulated state; the grouping's own (its episodes, without its simulation)."""
        state = {field.name: copy.deepcopy(getattr(self, field.name)) for field in attrs.fields(type(self))
                 if not field.init and field.name not in ("_simulation", "_typing", "_gross")}
        for name in ("_typing", "_gross"):  # none before the measurement begins (a checkpoint while settling)
            held = getattr(self, name)
            state[name] = None if held is None else held.checkpoint()
        return state

    def restore(self, state):
        state = dict(state)
        for name in ("_typing", "_gross"):
            held = state.pop(name)
            if held is not None:
                getattr(self, name).restore(held)
        super().restore(state)


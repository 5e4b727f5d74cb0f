"""Grain–base collision typing: the kernel's contact episodes grouped into interactions.

An interaction starts when a grain touches the base after a flight. A later episode of the same
grain belongs to it when the grain has not yet reached its apex since the last episode ended
(the gap is shorter than v_out/g) and was not disturbed in flight (its incoming velocity matches
free fall from the last outgoing one within ``disturbance`` m/s: otherwise another grain or the
wall hit it). Types follow ``granflow.diagnostics.collision_types``. Per interaction: grain, start
time, base phase at first contact, incoming and outgoing normal velocity (grain relative to
base, m/s), number of episodes, total contact time, energy gained from the base (J), type, then
the incoming (first contact) and outgoing (last separation) tangential velocity (the grain's
horizontal velocity, which is its velocity relative to the base along it: x, y components and
speed |v_t|, m/s) and spin (the grain's angular velocity: x, y, z components and |ω|, rad/s; zero
when the grains do not rotate). Per type, the mean incoming and outgoing |v_t| and |ω| (NaN
without interactions of the type). Episodes still open when the run ends are included as if
they ended then.
"""
import math
import types

import attrs
import numpy as np

from granflow.config.fields import number
from granflow.contact.impact import contact_time as law_contact_time
from granflow.diagnostics.base import Diagnostic, own_open_episodes
from granflow.diagnostics.collision_types import (COLLISION_TYPES, EXTENDED_CONTACT_TIME_FACTOR, EXTENDED_MIN_EPISODES,
                                                  FLAG_ATTRIBUTES, collision_type)
from granflow.diagnostics.species_split import shares
from granflow.diagnostics.species_typing import typing_by_species
from granflow.variable import Column, Variable

INTERACTION_FIELDS = {
    # name: (units, long_name)
    "interaction_grain": ("1", "grain index of the interaction"),
    "interaction_start": ("s", "time of first contact"),
    "interaction_base_phase": ("rad", "base phase at first contact"),
    "interaction_incoming_velocity": ("m s-1", "normal velocity of the grain relative to the base at first contact"),
    "interaction_outgoing_velocity": ("m s-1", "normal velocity of the grain relative to the base at last separation"),
    "interaction_episodes": ("1", "number of contact episodes"),
    "interaction_contact_time": ("s", "total contact time"),
    "interaction_energy_gained": ("J", "work done by the base on the grain during the interaction"),
}

TANGENTIAL_FIELDS = {
    # name: (units, long_name, episode column: of the first episode when "_in", of the last when "_out")
    "interaction_incoming_tangential_velocity_x": ("m s-1", "x component of the grain's tangential (horizontal) "
                                                   "velocity at first contact", "grain_velocity_x_in"),
    "interaction_incoming_tangential_velocity_y": ("m s-1", "y component of the grain's tangential (horizontal) "
                                                   "velocity at first contact", "grain_velocity_y_in"),
    "interaction_outgoing_tangential_velocity_x": ("m s-1", "x component of the grain's tangential (horizontal) "
                                                   "velocity at last separation", "grain_velocity_x_out"),
    "interaction_outgoing_tangential_velocity_y": ("m s-1", "y component of the grain's tangential (horizontal) "
                                                   "velocity at last separation", "grain_velocity_y_out"),
    "interaction_incoming_spin_x": ("rad s-1", "x component of the grain's angular velocity at first contact",
                                    "grain_spin_x_in"),
    "interaction_incoming_spin_y": ("rad s-1", "y component of the grain's angular velocity at first contact",
                                    "grain_spin_y_in"),
    "interaction_incoming_spin_z": ("rad s-1", "z component of the grain's angular velocity at first contact",
                                    "grain_spin_z_in"),
    "interaction_outgoing_spin_x": ("rad s-1", "x component of the grain's angular velocity at last separation",
                                    "grain_spin_x_out"),
    "interaction_outgoing_spin_y": ("rad s-1", "y component of the grain's angular velocity at last separation",
                                    "grain_spin_y_out"),
    "interaction_outgoing_spin_z": ("rad s-1", "z component of the grain's angular velocity at last separation",
                                    "grain_spin_z_out"),
}
"""Per-interaction components of the tangential velocity and the spin, from the episode log."""

SPEEDS = {
    # name: (units, long_name, the components it is the magnitude of)
    "interaction_incoming_tangential_speed": ("m s-1", "tangential (horizontal) speed |v_t| of the grain at first "
                                              "contact", ("interaction_incoming_tangential_velocity_x",
                                                          "interaction_incoming_tangential_velocity_y")),
    "interaction_outgoing_tangential_speed": ("m s-1", "tangential (horizontal) speed |v_t| of the grain at last "
                                              "separation", ("interaction_outgoing_tangential_velocity_x",
                                                             "interaction_outgoing_tangential_velocity_y")),
    "interaction_incoming_spin": ("rad s-1", "angular speed |omega| of the grain at first contact",
                                  tuple(f"interaction_incoming_spin_{axis}" for axis in "xyz")),
    "interaction_outgoing_spin": ("rad s-1", "angular speed |omega| of the grain at last separation",
                                  tuple(f"interaction_outgoing_spin_{axis}" for axis in "xyz")),
}
"""Per-interaction magnitudes of the tangential velocity and the spin; each type's mean of each is
the scalar ``mean_<name without interaction_>_type_<type>`` (e.g. ``mean_incoming_spin_type_I``)."""

FRACTIONS = {kind: Column(f"fraction_type_{kind}", "f8", "1", f"fraction of interactions of type {kind}")
             for kind in COLLISION_TYPES}
"""Summary column of each collision type's share of the interactions."""

SHARES = {kind: Column(f"heat_flux_share_type_{kind}", "f8", "1",
                       f"share of the base's energy input carried by type {kind} interactions")
          for kind in COLLISION_TYPES}
"""Summary column of each collision type's share of the energy the base put in."""


@attrs.define
class CollisionTyping(Diagnostic):
    """Types every grain–base interaction of the measurement (see the module docstring); a
    sweep's summary tabulates the type fractions and energy shares."""

    name = "collision_typing"
    needs_base = True
    needs_episode_details = True
    extended_episodes: int = number(EXTENDED_MIN_EPISODES, doc="episodes that make an interaction extended type II",
                                    integer=True, minimum=2)
    extended_contact_factor: float = number(EXTENDED_CONTACT_TIME_FACTOR, minimum=1,
                                            doc="contact time, in Hertz contact times, that makes it extended type II")
    disturbance: float = number(0.02, minimum=0, exclusive_minimum=True,
                                doc="velocity mismatch (m/s) that marks a flight as disturbed")
    phase_bins: int = number(36, doc="bins of base phase for the phase-resolved heat flux", integer=True, minimum=1)
    _open: dict = attrs.field(factory=dict, init=False)
    _closed: list = attrs.field(factory=list, init=False)
    _simulation: object = attrs.field(default=None, init=False)

    @classmethod
    def summary_columns(cls):
        return (*FRACTIONS.values(), *SHARES.values())

    def begin(self, simulation):
        self._simulation = simulation

    def record(self, interval):
        episodes = interval.episodes
        for k in range(len(episodes["grain"])):
            self._add({name: values[k] for name, values in episodes.items()})

    def _add(self, episode):
        grain = int(episode["grain"])
        current = self._open.get(grain)
        if current is not None and self._continues(current[-1], episode):
            current.append(episode)
            return
        if current is not None:
            self._closed.append(current)
        self._open[grain] = [episode]

    def _continues(self, last, episode):
        gravity = self._simulation.config.run.gravity
        gap = episode["start"] - last["end"]
        rising = max(0.0, last["grain_velocity_out"])
        if gravity > 0.0 and gap > rising / gravity:
            return False  # the grain passed its apex in between
        expected = last["grain_velocity_out"] - gravity * gap
        return abs(episode["grain_velocity_in"] - expected) <= self.disturbance

    def interactions(self):
        """Every interaction so far (open ones included), as a dict of arrays."""
        groups = self._closed + list(self._open.values())
        groups.sort(key=lambda group: group[0]["start"])
        rows = [self._summarise(group) for group in groups]
        names = list(INTERACTION_FIELDS) + ["interaction_type"] + list(TANGENTIAL_FIELDS)
        table = {name: np.array([row[k] for row in rows]) for k, name in enumerate(names)}
        for name, (_, _, components) in SPEEDS.items():
            table[name] = np.sqrt(sum(table[c] * table[c] for c in components))
        return table

    def _summarise(self, group):
        s = self._simulation
        first, last = group[0], group[-1]
        incoming = first["grain_velocity_in"] - first["base_velocity_in"]
        contact_time = sum(e["end"] - e["start"] for e in group)
        reference = _reference_contact_time(s, int(first["grain"]), max(abs(incoming), 1e-6))
        kind = collision_type(len(group), contact_time, reference, extended_episodes=self.extended_episodes,
                              extended_factor=self.extended_contact_factor)
        return (int(first["grain"]), first["start"], float(s.driver.phase(first["start"])), incoming,
                last["grain_velocity_out"] - last["base_velocity_out"], len(group), contact_time,
                sum(e["work"] for e in group), COLLISION_TYPES.index(kind) + 1,
                *(float((first if column.endswith("_in") else last)[column])
                  for _, _, column in TANGENTIAL_FIELDS.values()))

    def results(self):
        s = self._simulation
        # a grain of this replica riding the base at the end counts
        self.record(types.SimpleNamespace(episodes=own_open_episodes(self, s)))
        table = self.interactions()
        codes = table["interaction_type"]
        energy = table["interaction_energy_gained"]
        type_shares = shares(codes - 1, energy, len(COLLISION_TYPES))
        variables = {name: Variable(table[name], units, long_name, ("interaction",), events=True)
                     for name, (units, long_name) in INTERACTION_FIELDS.items()}
        variables["interaction_type"] = Variable(codes.astype(np.int32), "1", "grain-base collision type",
                                                 ("interaction",), FLAG_ATTRIBUTES, events=True)
        for name, (units, long_name, _) in {**TANGENTIAL_FIELDS, **SPEEDS}.items():
            variables[name] = Variable(table[name], units, long_name, ("interaction",), events=True)
        for code, kind in enumerate(COLLISION_TYPES, start=1):
            chosen = codes == code
            for name, (units, long_name, _) in SPEEDS.items():
                mean = float(table[name][chosen].mean()) if chosen.any() else math.nan
                variables[f"mean_{name[len('interaction_'):]}_type_{kind}"] = Variable(
                    mean, units, f"mean {long_name} in type {kind} interactions")
            variables[f"collisions_type_{kind}"] = Variable(int(chosen.sum()), "1", f"type {kind} interactions")
            variables[FRACTIONS[kind].name] = FRACTIONS[kind].variable(float(chosen.mean()) if codes.size else math.nan)
            variables[SHARES[kind].name] = SHARES[kind].variable(float(type_shares[code - 1]))
        variables.update(self._phase_resolved(table))
        variables.update(typing_by_species(s, table))  # per species, for a bed of several
        return variables

    def _phase_resolved(self, table):
        s = self._simulation
        edges = np.linspace(0.0, 2.0 * math.pi, self.phase_bins + 1)
        energy, _ = np.histogram(table["interaction_base_phase"], edges, weights=table["interaction_energy_gained"])
        duration = s.step_count * s.dt - s.measure_start
        return {
            "phase_bin_centre": Variable(0.5 * (edges[:-1] + edges[1:]), "rad", "base phase at first contact",
                                         ("phase_bin",)),
            "heat_flux_by_phase": Variable(energy / duration / s.base_area, "W m-2",
                                           "heat flux carried by interactions starting in each phase bin "
                                           "(sums to the heat flux of all typed interactions)", ("phase_bin",)),
        }


def _reference_contact_time(simulation, grain, velocity):
    """The contact time (s) of a grain of ``grain``'s species meeting the base at ``velocity``
    (m/s), with its species' grain–base model at m_eff = m and R_eff = r of its reference grain."""
    entry = simulation.config.pair_models["grain_base"].table[simulation.state.species[grain]]
    return law_contact_time(entry.contact.law, entry.effective_mass, velocity, entry.effective_radius)

"""Segregation of a bed of several species: each species' height, a segregation index, and the
rise of an intruder (the Brazil-nut effect).

Heights are of grain centres, in m above the base's mean position z̄_b (the mean of z_b over one
base period; z_b itself for a base at rest), at the end of each output interval of the
measurement. A species' height is that of its centre of mass, h_s = Σ m_i z_i / Σ m_i over its
grains.

The segregation index of species a and b (parameters ``species_a``, ``species_b``),

    S = 2 (h_b − h_a) / (h_a + h_b),

is the difference of their centre-of-mass heights normalised by their mean: 0 for a mixed bed,
positive when b lies above a (b segregated to the top), negative for the reverse; |S| ≤ 2
while both heights are positive.
It belongs to the family of height-based segregation measures of vibrated binary beds, which
compare the mean heights of the large and the small grains (e.g. the segregation parameter of
Trujillo, Alam & Herrmann, Europhys. Lett. 64, 190 (2003); reviewed by Kudrolli, Rep. Prog.
Phys. 67, 209 (2004)); this normalised-difference form, with mass-weighted heights, is ours. By
default a is the species of the smallest reference radius and b that of the largest (the first
and the last species when the radii tie), so S > 0 is the Brazil-nut effect. With more than two
species it compares those two only; the heights of every species are written, so any other pair
can be formed from ``species_height``. A one-species bed has no index (NaN).

The intruder (parameter ``intruder``, a species name; usually a species of one large grain):
its centre-of-mass height h_I against a level h_L per interval, either ``rise_level`` (m above
z̄_b) or the bed's surface estimate, the ``surface_quantile`` quantile of the heights of all
other grains' centres at that interval. Its rise time is the first time (s since the
measurement started) at which h_I ≥ h_L at an interval's end; NaN if it never does.
"""
import math

import attrs
import numpy as np

from granflow.config.fields import number, text
from granflow.diagnostics.base import Diagnostic
from granflow.diagnostics.species_split import SPECIES_DIM, species_names, species_variable
from granflow.errors import ConfigError
from granflow.variable import Column, Variable

INTERVAL_DIM = "interval"
"""The dimension of per-interval series (as the heat flux per interval)."""

FINAL_INDEX = Column("final_segregation_index", "f8", "1", "segregation index S at the end of the measurement")
RISE_TIME = Column("intruder_rise_time", "f8", "s",
                   "time after the measurement start at which the intruder first reached its level (NaN: never)")
PERIOD_SAMPLES = 1024
"""Samples of z_b over one base period that z̄_b is the mean of."""


def segregation_index(height_a, height_b):
    """S = 2 (h_b − h_a) / (h_a + h_b) (1) of the centre-of-mass heights h_a, h_b (m; scalars or
    arrays); NaN where h_a + h_b = 0."""
    height_a, height_b = np.asarray(height_a, dtype=float), np.asarray(height_b, dtype=float)
    total = height_a + height_b
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total != 0.0, 2.0 * (height_b - height_a) / np.where(total != 0.0, total, 1.0), math.nan)


def species_heights(z, mass, species, count):
    """The centre-of-mass height (m) of each species 0..count−1 of grains at heights ``z`` (m)
    with masses ``mass`` (kg) and species indices ``species``, (count,); NaN for an empty one."""
    weight = np.bincount(species, mass, count)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(weight > 0, np.bincount(species, mass * z, count) / np.where(weight > 0, weight, 1.0), math.nan)


def rise_time(times, height, level):
    """The first of ``times`` (s) at which ``height`` ≥ ``level`` (m, per time), NaN if none."""
    reached = np.flatnonzero(np.asarray(height) >= np.asarray(level))
    return float(times[reached[0]]) if reached.size else math.nan


def default_pair(species):
    """(a, b): the indices of the species of the smallest and of the largest reference radius
    (the first and the last on ties)."""
    radii = [s.reference_radius for s in species]
    return int(np.argmin(radii)), len(radii) - 1 - int(np.argmax(radii[::-1]))


@attrs.define
class Segregation(Diagnostic):
    """Per output interval, the height of each species' centre of mass above the base's mean
    position (m), the segregation index S of two species (1) and, for an ``intruder`` species,
    its rise time (s) — see the module docstring for the definitions. A sweep's summary
    tabulates the final index and the rise time."""

    name = "segregation"
    species_a: str = text(None, doc="species below in S = 2 (h_b - h_a)/(h_a + h_b) (default: smallest radius)",
                          optional=True)
    species_b: str = text(None, doc="species above in S (default: the species of the largest radius)", optional=True)
    intruder: str = text(None, doc="species whose rise time is measured (none: no rise time)", optional=True)
    rise_level: float = number(None, doc="height above the base's mean position, m, that the intruder rises to "
                               "(default: the bed's surface estimate)", optional=True)
    surface_quantile: float = number(0.8, doc="quantile of the other grains' centre heights that estimates the "
                                     "bed's surface", minimum=0, maximum=1)
    _names: tuple = attrs.field(default=(), init=False)
    _pair: tuple = attrs.field(default=(0, 0), init=False)
    _intruder: int = attrs.field(default=-1, init=False)
    _base: float = attrs.field(default=0.0, init=False)
    _start: float = attrs.field(default=0.0, init=False)
    _times: list = attrs.field(factory=list, init=False)
    _heights: list = attrs.field(factory=list, init=False)
    _levels: list = attrs.field(factory=list, init=False)

    @classmethod
    def summary_columns(cls):
        return (FINAL_INDEX, RISE_TIME)

    def begin(self, simulation):
        species = simulation.config.grains.species
        self._names = species_names(simulation)
        a, b = default_pair(species)
        self._pair = (self._index("species_a", self.species_a, a), self._index("species_b", self.species_b, b))
        self._intruder = self._index("intruder", self.intruder, -1)
        driver = simulation.driver
        if math.isfinite(driver.period) and driver.period > 0:
            self._base = float(np.mean(driver.motion(np.linspace(0.0, driver.period, PERIOD_SAMPLES,
                                                                 endpoint=False))[0]))
        else:
            self._base = float(driver.motion(0.0)[0])
        self._start = simulation.step_count * simulation.dt

    def _index(self, key, name, default):
        if name is None:
            return default
        if name not in self._names:
            raise ConfigError(f"diagnostics.{self.name}.{key}", f"unknown species {name!r} "
                                                                f"(known: {', '.join(self._names)})")
        return self._names.index(name)

    def record(self, interval):
        state = interval.state
        z = state.position[:, 2] - self._base
        self._times.append(interval.end)
        self._heights.append(species_heights(z, state.mass, state.species, len(self._names)))
        if self._intruder >= 0:
            others = z[state.species != self._intruder]
            surface = float(np.quantile(others, self.surface_quantile)) if others.size else math.nan
            self._levels.append(self.rise_level if self.rise_level is not None else surface)

    def results(self):
        heights = np.array(self._heights).reshape(len(self._times), len(self._names))
        a, b = self._pair
        index = segregation_index(heights[:, a], heights[:, b]) if a != b else np.full(len(self._times), math.nan)
        names = self._names
        variables = {
            "segregation_time": Variable(np.array(self._times), "s", "time at the end of each output interval",
                                         (INTERVAL_DIM,)),
            "species_height": species_variable(
                heights, "m", "height of each species' centre of mass above the base's mean position", names,
                (INTERVAL_DIM, SPECIES_DIM)),
            "segregation_index": Variable(index, "1", f"segregation index 2 (h_b - h_a)/(h_a + h_b) of "
                                                      f"a = {names[a]}, b = {names[b]}", (INTERVAL_DIM,)),
            FINAL_INDEX.name: FINAL_INDEX.variable(float(index[-1]) if index.size else math.nan),
        }
        if self._intruder >= 0:
            variables.update(self._rise(heights[:, self._intruder]))
        return variables

    @classmethod
    def combine(cls, results):
        """As ``Diagnostic.combine``, but the rise time is the mean over the replicas whose
        intruder rose (NaN if none did), and ``intruder_risen_fraction`` (1) says how many did."""
        combined = super().combine(results)
        if RISE_TIME.name in combined:
            times = np.array([result[RISE_TIME.name].value for result in results], dtype=float)
            risen = np.isfinite(times)
            combined[RISE_TIME.name] = Variable(float(times[risen].mean()) if risen.any() else math.nan, "s",
                                                f"{RISE_TIME.long_name} (mean over the replicas whose intruder rose)")
            combined["intruder_risen_fraction"] = Variable(float(risen.mean()), "1",
                                                           "fraction of the replicas whose intruder reached its level")
        return combined

    def _rise(self, height):
        times, level = np.array(self._times), np.array(self._levels, dtype=float)
        name = self._names[self._intruder]
        first, last = (float(height[0]), float(height[-1])) if height.size else (math.nan, math.nan)
        return {
            "intruder_level": Variable(level, "m", f"level the intruder ({name}) rises to, above the base's mean "
                                                   "position", (INTERVAL_DIM,)),
            RISE_TIME.name: RISE_TIME.variable(rise_time(times - self._start, height, level)),
            "intruder_start_height": Variable(first, "m", "intruder height after the first output interval"),
            "intruder_final_height": Variable(last, "m", "intruder height at the end of the measurement"),
            "intruder_rise": Variable(last - first, "m", "intruder_final_height - intruder_start_height"),
        }

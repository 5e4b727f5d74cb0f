"""Height profiles of number density and granular temperature, from the output frames."""
import math

import attrs
import numpy as np

from granflow.config.fields import number
from granflow.diagnostics.base import Diagnostic
from granflow.diagnostics.species_split import SPECIES_DIM, several, species_names, species_variable
from granflow.variable import Variable

SPECIES_PROFILES = {
    "number_density": ("m-3", "mean number density of grain centres"),
    "granular_temperature": ("m2 s-2", "granular temperature <|v - <v>|^2>/3"),
    "mean_vertical_velocity": ("m s-1", "mean vertical velocity <v_z>"),
}
"""The profiles a bed of several species also gets per species (``NAME_by_species``)."""


@attrs.define
class Profiles(Diagnostic):
    """Number density n(z) (m⁻³) and granular temperature T(z) = <|v − <v>(z)|²>/3 (m² s⁻²)
    against the height z of the grain centres above the base's lowest position, sampled at every
    output frame of the measurement, in ``bins`` bins up to ``height`` (m; default 30 grain radii:
    of the largest species' reference radius — its radius, or a distribution's median — when the
    bed has several). Its results are profiles, not scalars, so a sweep's summary has no column
    of it (the ``contact-laws`` figure reads the profiles from the points' run files).

    A bed of several species also gets each species' profiles, ``SPECIES_PROFILES`` with
    ``_by_species`` added, dimensions (height_bin, species) (``granflow.diagnostics.species_split``):
    its number density (m⁻³; they sum over species to n(z)), its granular temperature about its
    own mean velocity in the bin (m² s⁻²) and its mean vertical velocity <v_z> (m s⁻¹).
    """

    name = "profiles"
    needs_base = True
    bins: int = number(40, doc="number of height bins", integer=True, minimum=1)
    height: float = number(None, doc="top of the profiles, m (default 30 grain radii)", minimum=0,
                           exclusive_minimum=True, optional=True)
    _edges: object = attrs.field(default=None, init=False)
    _count: object = attrs.field(default=None, init=False)
    _momentum: object = attrs.field(default=None, init=False)
    _square: object = attrs.field(default=None, init=False)
    _frames: int = attrs.field(default=0, init=False)
    _area: float = attrs.field(default=0.0, init=False)
    _species: int = attrs.field(default=1, init=False)
    _names: tuple = attrs.field(default=(), init=False)

    def begin(self, simulation):
        top = self.height if self.height is not None else 30.0 * max(
            species.reference_radius for species in simulation.config.grains.species)
        self._edges = np.linspace(0.0, top, self.bins + 1)
        self._names = species_names(simulation) if several(simulation) else ("",)
        self._species = len(self._names)
        cells = self.bins * self._species  # (height bin, species) cells, bin-major
        self._count = np.zeros(cells)
        self._momentum = np.zeros((cells, 3))
        self._square = np.zeros(cells)
        self._area = simulation.base_area

    def record(self, interval):
        z, v = interval.state.position[:, 2], interval.state.velocity
        which = np.digitize(z, self._edges) - 1
        inside = (which >= 0) & (which < self.bins)
        which, v = which[inside], v[inside]
        if self._species > 1:
            which = which * self._species + np.asarray(interval.state.species)[inside]
        cells = self._count.size
        self._count += np.bincount(which, minlength=cells)
        for k in range(3):
            self._momentum[:, k] += np.bincount(which, v[:, k], cells)
        self._square += np.bincount(which, np.einsum("ij,ij->i", v, v), cells)
        self._frames += 1

    def results(self):
        shape = (self.bins, self._species)
        count, square = self._count.reshape(shape), self._square.reshape(shape)
        momentum = self._momentum.reshape((*shape, 3))
        if self._species == 1:
            profiles = self._profiles(count[:, 0], momentum[:, 0], square[:, 0])
            del profiles["mean_vertical_velocity"]  # a one-species bed's file is as it always was
            return profiles
        profiles = self._profiles(count.sum(axis=1), momentum.sum(axis=1), square.sum(axis=1))
        del profiles["mean_vertical_velocity"]
        each = [self._profiles(count[:, k], momentum[:, k], square[:, k]) for k in range(self._species)]
        for name, (units, long_name) in SPECIES_PROFILES.items():
            profiles[f"{name}_by_species"] = species_variable(
                np.stack([profile[name].value for profile in each], axis=1), units, f"{long_name} of each species",
                self._names, ("height_bin", SPECIES_DIM))
        return profiles

    def _profiles(self, count, momentum, square):
        """The profiles of grains with bin counts ``count``, velocity sums ``momentum`` ((bins, 3),
        m s⁻¹) and sums of |v|² (m² s⁻²) per bin."""
        with np.errstate(invalid="ignore", divide="ignore"):
            mean_velocity = momentum / count[:, None]
            temperature = (square / count - np.einsum("ij,ij->i", mean_velocity, mean_velocity)) / 3.0
        width = self._edges[1] - self._edges[0]
        density = count / (max(self._frames, 1) * self._area * width)
        centres = 0.5 * (self._edges[:-1] + self._edges[1:])
        values = {"number_density": density, "granular_temperature": np.where(count > 1, temperature, math.nan),
                  "mean_vertical_velocity": mean_velocity[:, 2]}
        return {
            "profile_height": Variable(centres, "m", "height of the bin centre above the base's lowest position",
                                       ("height_bin",)),
            **{name: Variable(values[name], units, long_name, ("height_bin",))
               for name, (units, long_name) in SPECIES_PROFILES.items()},
        }

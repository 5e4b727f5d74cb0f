"""Grain species: the populations a bed is made of (``grains``), their radii, masses and materials.

``grains`` is one species written as a mapping (``{count, radius, mass, ...}``: the paper's
monodisperse bed; its species is named ``grains``), a list of species, or a mapping
``{species: [...], packing}``. A species has a ``name`` (unique), a ``count``, a radius that is
a number, a distribution (``{distribution: uniform, min, max}`` or ``{distribution: lognormal,
median, sigma, [min], [max]}``) or an explicit list of radii, exactly one of ``mass`` (per grain)
and ``density`` (mass = ρ (4/3) π r³ per grain), ``inertia_factor``, ``initial_speed`` and,
for the material contact laws, ``young_modulus`` and ``poisson_ratio``.

Per-grain radii are drawn from each replica's generator (seed run.seed + replica) before
insertion; a species of one radius draws nothing, so a monodisperse bed starts as it always has.
Quantities that stand for a whole species — the radius and mass a restitution is calibrated at,
those of ``dt: auto`` — are its ``reference_radius`` (the radius, or the distribution's median)
and ``reference_mass``.
"""
import math
import re

import attrs
import numpy as np

from granflow.config.fields import construct, join, number, parse_number, structure, text
from granflow.errors import ConfigError

DEFAULT_INERTIA_FACTOR = 0.4
"""I = f m r² of a solid sphere (``inertia_factor``)."""
SINGLE_SPECIES_NAME = "grains"
"""The name of the species of a ``grains`` section written as one mapping."""
DISTRIBUTIONS = ("uniform", "lognormal")
NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
"""A species name: an identifier."""


@attrs.frozen
class RadiusDistribution:
    """Per-grain radii (m): ``uniform`` on [min, max]; ``lognormal`` with ``median`` and ``sigma``
    (the standard deviation of ln r), truncated to [min, max] where given; ``list``: ``values``,
    the radii in grain order."""

    distribution: str
    median: float = None
    sigma: float = None
    min: float = None
    max: float = None
    values: tuple = ()

    def draw(self, count, rng):
        """``count`` radii (m) drawn from the numpy Generator ``rng`` (the listed ones for ``list``)."""
        if self.distribution == "list":
            return np.array(self.values, dtype=float)
        if self.distribution == "uniform":
            return rng.uniform(self.min, self.max, count)
        from scipy.stats import truncnorm  # imported on use: only lognormal beds need it

        low, high = (-np.inf if self.min is None else math.log(self.min / self.median) / self.sigma,
                     np.inf if self.max is None else math.log(self.max / self.median) / self.sigma)
        return self.median * np.exp(self.sigma * truncnorm.rvs(low, high, size=count, random_state=rng))

    @property
    def reference(self):
        """The median radius, m (of the truncated distribution's range for lognormal: its median
        clipped into [min, max])."""
        if self.distribution == "list":
            return float(np.median(self.values))
        if self.distribution == "uniform":
            return 0.5 * (self.min + self.max)
        return float(np.clip(self.median, self.min or 0.0, self.max or math.inf))

    @property
    def largest(self):
        """The largest radius it can give, m (None: unbounded)."""
        return max(self.values) if self.distribution == "list" else self.max

    def to_dict(self):
        if self.distribution == "list":
            return list(self.values)
        data = {"distribution": self.distribution, "median": self.median, "sigma": self.sigma,
                "min": self.min, "max": self.max}
        return {key: value for key, value in data.items() if value is not None}


def parse_radius(value, path):
    """A species' radius: a positive number (m), a list of them, or a distribution mapping."""
    if isinstance(value, list):
        if not value:
            raise ConfigError(path, "an explicit list of radii must not be empty")
        return RadiusDistribution("list", values=tuple(
            parse_number(item, join(path, k), minimum=0, exclusive_minimum=True) for k, item in enumerate(value)))
    if not isinstance(value, dict):
        return parse_number(value, path, minimum=0, exclusive_minimum=True)
    kind = value.get("distribution")
    if kind not in DISTRIBUTIONS:
        raise ConfigError(join(path, "distribution"), f"must be one of {', '.join(map(repr, DISTRIBUTIONS))}, "
                                                      f"got {kind!r}")
    allowed = ("min", "max") if kind == "uniform" else ("median", "sigma", "min", "max")
    for key in value:
        if key != "distribution" and key not in allowed:
            raise ConfigError(join(path, key), f"unknown key for a {kind} distribution (known: {', '.join(allowed)})")
    bounds = {key: parse_number(value[key], join(path, key), minimum=0, exclusive_minimum=True)
              for key in ("min", "max") if key in value}
    required = ("min", "max") if kind == "uniform" else ("median", "sigma")
    for key in required:
        if key not in value:
            raise ConfigError(join(path, key), f"missing (required for a {kind} distribution)")
    if "min" in bounds and "max" in bounds and bounds["min"] > bounds["max"]:
        raise ConfigError(join(path, "min"), f"{bounds['min']:g} m is above max = {bounds['max']:g} m")
    if kind == "uniform":
        return RadiusDistribution(kind, **bounds)
    median = parse_number(value["median"], join(path, "median"), minimum=0, exclusive_minimum=True)
    sigma = parse_number(value["sigma"], join(path, "sigma"), minimum=0, exclusive_minimum=True)
    return RadiusDistribution(kind, median=median, sigma=sigma, **bounds)


@attrs.frozen
class Species:
    """One kind of grain: how many, their radii, masses, moment-of-inertia factor, initial speed
    and material (for the material contact laws)."""

    name: str = text(SINGLE_SPECIES_NAME, doc="species name (unique; used by contacts.<pair>.species)")
    count: int = number(None, doc="number of grains (the length of an explicit list of radii if omitted)",
                        integer=True, minimum=1, optional=True)
    radius: object = attrs.field(default=None, metadata={"parse": parse_radius, "doc": (
        "grain radius in m: a number, a list of radii, or {distribution: uniform, min, max} / "
        "{distribution: lognormal, median, sigma, [min], [max]}")})
    mass: float = number(None, doc="grain mass, kg (or give density)", minimum=0, exclusive_minimum=True,
                         optional=True)
    density: float = number(None, doc="grain density, kg m-3: mass = density (4/3) pi r^3 per grain (or give mass)",
                            minimum=0, exclusive_minimum=True, optional=True)
    inertia_factor: float = number(DEFAULT_INERTIA_FACTOR, doc="moment of inertia I = inertia_factor m r² "
                                   "(0.4: a solid sphere; used when a pair type has tangential or rolling "
                                   "sub-models)", minimum=0, maximum=1, exclusive_minimum=True)
    initial_speed: float = number(0.1, doc="RMS speed of the random initial velocities, m s-1", minimum=0)
    young_modulus: float = number(None, doc="Young's modulus E, Pa (for the material contact laws)",
                                  minimum=0, exclusive_minimum=True, optional=True)
    poisson_ratio: float = number(None, doc="Poisson's ratio (for the material contact laws)", minimum=-1,
                                  maximum=0.5, exclusive_minimum=True, exclusive_maximum=True, optional=True)

    @property
    def reference_radius(self):
        """The radius standing for the species (its radius, or its distribution's median), m."""
        return self.radius if isinstance(self.radius, float) else self.radius.reference

    @property
    def reference_mass(self):
        """The mass of a grain of the reference radius, kg."""
        return self.mass if self.mass is not None else self.density * 4.0 / 3.0 * math.pi * self.reference_radius**3

    @property
    def largest_radius(self):
        """The largest radius of the species, m (None: an unbounded distribution)."""
        return self.radius if isinstance(self.radius, float) else self.radius.largest

    def radii(self, rng):
        """The radii (m) of this species' grains, (count,): drawn from ``rng`` for a distribution."""
        if isinstance(self.radius, float):
            return np.full(self.count, self.radius)
        return self.radius.draw(self.count, rng)

    def masses(self, radii):
        """The masses (kg) of grains of these radii (m)."""
        if self.mass is not None:
            return np.full(len(radii), self.mass)
        return self.density * 4.0 / 3.0 * math.pi * radii**3

    def to_dict(self):
        data = {"name": self.name, "count": self.count,
                "radius": self.radius if isinstance(self.radius, float) else self.radius.to_dict(),
                "mass": self.mass, "density": self.density, "inertia_factor": self.inertia_factor,
                "initial_speed": self.initial_speed, "young_modulus": self.young_modulus,
                "poisson_ratio": self.poisson_ratio}
        return {key: value for key, value in data.items() if value is not None}


def species_from_dict(data, path):
    """A Species from its mapping at key path ``path``: a count (or an explicit list of radii),
    a radius and exactly one of mass and density."""
    species = structure(Species, data, path)
    if not NAME_PATTERN.fullmatch(species.name):
        raise ConfigError(join(path, "name"), f"must be letters, digits and underscores (it names species pairs "
                                              f"as 'a-b' and the file's grain_species flags), got {species.name!r}")
    listed = isinstance(species.radius, RadiusDistribution) and species.radius.distribution == "list"
    if species.count is None and not listed:
        raise ConfigError(join(path, "count"), "missing (required)")
    if species.radius is None:
        raise ConfigError(join(path, "radius"), "missing (required)")
    if species.count is None:
        species = attrs.evolve(species, count=len(species.radius.values))
    elif listed and species.count != len(species.radius.values):
        raise ConfigError(join(path, "count"), f"{species.count} does not match the {len(species.radius.values)} "
                                               f"radii listed in {join(path, 'radius')}")
    if (species.mass is None) == (species.density is None):
        given = "both" if species.mass is not None else "neither"
        raise ConfigError(join(path, "mass"), f"give exactly one of mass and density ({given} given)")
    return species


@attrs.frozen
class GrainsSection:
    """``grains``: the species of the bed (at least one) and the solid fraction of the column
    they are inserted into. ``form``: how it was written — ``mapping`` (one species, whose
    plain data ``to_dict`` gives back unchanged), ``list`` or ``species`` (``{species: [...]}``)."""

    species: tuple
    packing: float = number(0.2, doc="solid fraction of the column the grains are inserted into",
                            minimum=0, maximum=0.4, exclusive_minimum=True)
    form: str = "mapping"

    def key(self, index, field):
        """The config key path of species ``index``'s ``field``."""
        prefix = {"mapping": "grains", "list": f"grains.{index}", "species": f"grains.species.{index}"}[self.form]
        return f"{prefix}.{field}"

    @property
    def count(self):
        """Grains per replica (all species)."""
        return sum(species.count for species in self.species)

    @property
    def names(self):
        return tuple(species.name for species in self.species)

    @property
    def default_inertia(self):
        """Whether every species has the default inertia factor (then a frictionless config's
        plain data leaves it out)."""
        return all(species.inertia_factor == DEFAULT_INERTIA_FACTOR for species in self.species)

    @property
    def mean_radius(self):
        """The species' reference radii averaged over their grain counts, m (a one-species bed's radius)."""
        if len(self.species) == 1:
            return self.species[0].reference_radius
        return sum(species.count * species.reference_radius for species in self.species) / self.count

    def draw(self, rng):
        """(radius m, mass kg, species index) per grain, each (count,), species after species;
        radii drawn from ``rng`` where a species has a distribution."""
        radii = [species.radii(rng) for species in self.species]
        masses = [species.masses(r) for species, r in zip(self.species, radii)]
        index = np.repeat(np.arange(len(self.species)), [species.count for species in self.species])
        return np.concatenate(radii), np.concatenate(masses), index

    def per_grain(self, attribute):
        """A species attribute (e.g. ``"inertia_factor"``) per grain, (count,)."""
        return np.repeat([float(getattr(species, attribute)) for species in self.species],
                         [species.count for species in self.species])

    def to_dict(self, with_inertia_factor=True):
        """Plain data; a single-mapping section gives back its mapping's keys in their order
        (``inertia_factor`` left out when ``with_inertia_factor`` is false)."""
        if self.form == "mapping":
            data = self.species[0].to_dict()
            if data.pop("name") != SINGLE_SPECIES_NAME:
                data = {"name": self.species[0].name, **data}
            data = {key: data[key] for key in ("name", "count", "radius", "mass", "density", "initial_speed")
                    if key in data} | {"packing": self.packing} | {
                key: data[key] for key in ("inertia_factor", "young_modulus", "poisson_ratio") if key in data}
            if not with_inertia_factor:
                del data["inertia_factor"]
            return data
        species = [item.to_dict() for item in self.species]
        if not with_inertia_factor:
            for item in species:
                del item["inertia_factor"]
        return {"species": species, "packing": self.packing}


def grains_from_dict(data, path="grains"):
    """The GrainsSection of ``grains``: one species as a mapping, a list of species, or
    ``{species: [...], packing}``."""
    if isinstance(data, list):
        return _listed(data, {}, path, "list")
    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a mapping or a list of species, got {type(data).__name__} {data!r}")
    if "species" in data:
        extra = [key for key in data if key not in ("species", "packing")]
        if extra:
            raise ConfigError(join(path, extra[0]), "unknown key beside species (known: species, packing)")
        if not isinstance(data["species"], list):
            raise ConfigError(join(path, "species"), f"must be a list of species, got {type(data['species']).__name__}")
        return _listed(data["species"], data, path, "species")
    rest = {key: value for key, value in data.items() if key != "packing"}
    packing = _packing(data, path)
    return construct(GrainsSection, {"species": (species_from_dict(rest, path),), **packing}, path)


def _listed(items, data, path, form):
    items_path = join(path, "species") if form == "species" else path
    if not items:
        raise ConfigError(items_path, "must list at least one species")
    species = tuple(species_from_dict(item, join(items_path, k)) for k, item in enumerate(items))
    seen = {}
    for k, item in enumerate(species):
        if item.name in seen:
            raise ConfigError(join(join(items_path, k), "name"), f"species name {item.name!r} is used twice "
                                                                  f"(also {join(items_path, seen[item.name])})")
        seen[item.name] = k
    return construct(GrainsSection, {"species": species, "form": form, **_packing(data, path)}, path)


def _packing(data, path):
    field = attrs.fields(GrainsSection).packing
    return {"packing": field.metadata["parse"](data["packing"], join(path, "packing"))} if "packing" in data else {}

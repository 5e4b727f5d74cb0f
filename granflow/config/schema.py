"""The config schema: one frozen attrs class per YAML section (SI units throughout)."""
import attrs

from granflow.config.contacts import PairContact, pair_models_from_dict
from granflow.config.fields import boolean, choice, component, component_list, join, number, section, section_list, structure, text
from granflow.config.species import GrainsSection, grains_from_dict
from granflow.errors import ConfigError

PAIR_TYPES = ("grain_grain", "grain_wall", "grain_base")


@attrs.frozen
class RunSection:
    """``run``: durations, time step, seed, gravity, backend and numerical guard."""

    duration: float = number(doc="measurement window after settling, s", minimum=0, exclusive_minimum=True)
    seed: int = number(doc="random seed (insertion and initial velocities)", integer=True, minimum=0)
    settle: float = number(0.0, doc="settling time before the measurement, s (not in the summaries)", minimum=0)
    dt: object = number("auto", doc="time step in s, or 'auto' (t_c/100 of the stiffest pair type)",
                        minimum=0, exclusive_minimum=True, keyword="auto")
    gravity: float = number(9.81, doc="gravitational acceleration (down), m s-2", minimum=0)
    backend: str = choice(("auto", "numba", "numpy"), "auto",
                          doc="step loop: numba (compiled), numpy (reference), auto (numba if installed)")
    max_overlap: float = number(0.05, doc="largest allowed overlap as a share of the contact's smaller grain radius",
                                minimum=0, maximum=1, exclusive_minimum=True)
    skin: float = number(0.1, doc="neighbour-list skin as a share of the smallest grain radius",
                         minimum=0, exclusive_minimum=True)
    replicas: int = number(1, doc="independent beds advanced together in one state (replica r: seed + r)",
                           integer=True, minimum=1)


@attrs.frozen
class CellSection:
    """``cell``: a vertical cylinder with a moving flat base, a side wall and an open top."""

    radius: float = number(doc="cylinder radius, m", minimum=0, exclusive_minimum=True)
    side_wall: bool = boolean(True, doc="whether the cylindrical side wall exists")
    base: bool = boolean(True, doc="whether the base exists (off: free grains)")


@attrs.frozen
class ExtraOutput:
    """One entry of ``output.extra``: a viewer output written beside the netCDF file as the run
    goes, frame for frame (``granflow export``'s formats)."""

    format: str = text(doc="a frames-only writer component name (ovito, vtk)")
    path: str = text(doc="the output file (its extension is added if missing)")


@attrs.frozen
class OutputSection:
    """``output``: where and how often frames are written."""

    path: str = text("granflow.nc", doc="output file (overridden by the CLI's -o)")
    interval: float = number(1e-3, doc="time between output frames (and flushes), s", minimum=0,
                             exclusive_minimum=True)
    format: str = text("netcdf", doc="writer component name")
    checkpoint_interval: float = number(None, doc="simulated time between checkpoints, s (none: no checkpoints)",
                                        minimum=0, exclusive_minimum=True, optional=True)
    extra: tuple = section_list(ExtraOutput, doc="viewer outputs written beside the netCDF file, every frame")


@attrs.frozen
class Config:
    """A whole validated run configuration."""

    run: RunSection
    cell: CellSection
    grains: GrainsSection
    pair_models: dict
    driver: object
    integrator: object
    diagnostics: tuple
    output: OutputSection

    @property
    def contacts(self):
        """{pair type: its model as written (``PairContact``; calibrated at its first species pair)}."""
        return {pair: models.default for pair, models in self.pair_models.items()}

    @property
    def rotating(self):
        """Whether the grains rotate: some species pair of some pair type has a tangential or
        rolling sub-model."""
        return any(contact.friction.active for pair in PAIR_TYPES for contact in self.pair_models[pair].contacts)

    def to_dict(self):
        """The resolved config as plain data (defaults filled; calibrated damping not included).

        ``grains.inertia_factor`` is left out when no grain rotates and it has its default, so
        a frictionless config has the same dict (and run identity) as before rotation existed."""
        from granflow.config.fields import unstructure

        grains = self.grains.to_dict(with_inertia_factor=self.rotating or not self.grains.default_inertia)
        return {"run": unstructure(self.run), "cell": unstructure(self.cell), "grains": grains,
                "contacts": {pair: self.pair_models[pair].to_dict() for pair in PAIR_TYPES},
                "integrator": unstructure(self.integrator), "driver": unstructure(self.driver),
                "diagnostics": unstructure(self.diagnostics), "output": unstructure(self.output)}


@attrs.frozen
class _TopLevel:
    """Key check and parsing of the generic sections; contacts need the grain mass first."""

    run: RunSection = section(RunSection, doc="run control", required=True)
    cell: CellSection = section(CellSection, doc="the cell", required=True)
    grains: GrainsSection = attrs.field(metadata={"parse": grains_from_dict, "doc": "the grains: one species, or a "
                                                  "list of species (granflow.config.species)"})
    contacts: dict = attrs.field(metadata={"doc": "contact laws per pair type"})
    driver: object = component("driver", doc="base motion")
    integrator: object = component("integrator", default=None, doc="time integrator")
    diagnostics: tuple = component_list("diagnostic", doc="diagnostics")
    output: OutputSection = section(OutputSection, doc="output")


def config_from_dict(data, registry=None):
    """A validated Config from the plain data of a YAML file (overrides already applied), its
    components looked up in ``registry`` (a ``granflow.registry.Registry``; default: the global one)."""
    from granflow.config.fields import build_component

    if not isinstance(data, dict):
        raise ConfigError("", f"the config must be a mapping of sections, got {type(data).__name__}")
    top = structure(_TopLevel, data, "", registry)
    integrator = top.integrator or build_component("integrator", {"type": "velocity_verlet"}, "integrator", registry)
    contacts = _pair_models_from_dict(top.contacts, top.grains, registry)
    config = Config(top.run, top.cell, top.grains, contacts, top.driver, integrator, top.diagnostics, top.output)
    _check_consistency(config)
    return config


def _pair_models_from_dict(data, grains, registry):
    if not isinstance(data, dict):
        raise ConfigError("contacts", f"must be a mapping of pair types, got {type(data).__name__}")
    for key in data:
        if key not in PAIR_TYPES:
            raise ConfigError(join("contacts", key), f"unknown pair type (known: {', '.join(PAIR_TYPES)})")
    models = {}
    for pair in PAIR_TYPES:
        if pair not in data:
            raise ConfigError(join("contacts", pair), "missing (required)")
        models[pair] = pair_models_from_dict(data[pair], join("contacts", pair), pair, grains, registry)
    return models


def _check_consistency(config):
    for index, species in enumerate(config.grains.species):
        largest = species.largest_radius
        if largest is not None and largest > config.cell.radius and config.cell.side_wall:
            raise ConfigError(config.grains.key(index, "radius"), f"grains ({largest} m) do not fit in the cell "
                                                                  f"(radius {config.cell.radius} m)")
    _check_fits(config.output.interval, "output.interval", config.run.duration, "run.duration")
    every = config.output.checkpoint_interval
    if every is not None and every < config.output.interval:
        raise ConfigError("output.checkpoint_interval", f"{every:g} s is shorter than output.interval = "
                                                        f"{config.output.interval:g} s (checkpoints follow frames)")
    if config.run.dt == "auto":
        for pair in PAIR_TYPES:
            models = config.pair_models[pair]
            for key, contact in [(None, models.default), *models.overrides.items()]:
                if contact.reference_velocity is None:
                    path = join("contacts", pair) if key is None else join(join(join("contacts", pair), "species"), key)
                    raise ConfigError(join(path, "reference_velocity"),
                                      "missing (run.dt: auto needs each pair type's reference velocity)")


FIT_TOLERANCE = 1e-3
"""A run measures a whole number of output intervals: the nearest to run.duration, which may
differ from it by at most this share of it (else the interval does not fit the duration)."""


def _check_fits(interval, interval_key, duration, duration_key):
    """ConfigError naming both keys unless a whole number of ``interval`` (s) comes within
    FIT_TOLERANCE of ``duration`` (s): a run measures what it was asked to, never a different
    duration (a long duration in short intervals always fits: the rounding is at most half an
    interval)."""
    count = duration / interval
    if round(count) < 1 or abs(count - round(count)) > FIT_TOLERANCE * count:
        raise ConfigError(interval_key, f"{interval:g} s does not fit {duration_key} = {duration:g} s a whole "
                                        f"number of times ({count:.4g} intervals); choose a divisor of {duration_key}")

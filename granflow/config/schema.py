"""The config schema: one frozen attrs class per YAML section (SI units throughout)."""
import attrs

from granflow.config.contacts import PairContact, pair_models_from_dict
from granflow.config.fields import (choice, choices, component, component_list, join, number, section, section_list,
                                    structure, text)
from granflow.config.species import GrainsSection, grains_from_dict
from granflow.errors import ConfigError

PAIR_TYPES = ("grain_grain", "grain_wall", "grain_base", "grain_lid")
"""Every pair type: grain–grain, then a grain and each kind of surface of the cell
(``granflow.cells.SURFACE_PAIR_TYPES``)."""
DEFAULT_GRAVITY = 9.81
"""m s-2, down: ``run.gravity: auto`` (its default), unless the cell is periodic in z."""


@attrs.frozen
class RunSection:
    """``run``: durations, time step, seed, gravity, backend and numerical guard."""

    duration: float = number(doc="measurement window after settling, s", minimum=0, exclusive_minimum=True)
    seed: int = number(doc="random seed (insertion and initial velocities)", integer=True, minimum=0)
    settle: float = number(0.0, doc="settling time before the measurement, s (not in the summaries)", minimum=0)
    dt: object = number("auto", doc="time step in s, or 'auto' (t_c/100 of the stiffest pair type)",
                        minimum=0, exclusive_minimum=True, keyword="auto")
    gravity: float = number("auto", doc="gravitational acceleration (down), m s-2, or 'auto': 9.81, or 0 in a cell "
                                        "periodic in z, which has no floor", minimum=0, keyword="auto")
    backend: str = choice(("auto", "numba", "numpy", "lammps"), "auto",
                          doc="step loop: numba (compiled), numpy (reference), auto (numba if installed), lammps "
                              "(LAMMPS' GRANULAR package: granflow.lammps)")
    max_overlap: float = number(0.05, doc="largest allowed overlap as a share of the contact's smaller grain radius",
                                minimum=0, maximum=1, exclusive_minimum=True)
    skin: float = number(0.1, doc="neighbour-list skin as a share of the smallest grain radius",
                         minimum=0, exclusive_minimum=True)
    replicas: int = number(1, doc="independent beds advanced together in one state (replica r: seed + r)",
                           integer=True, minimum=1)
    threads: object = number("auto", doc="threads of the compiled kernel, or 'auto' (every core for beds of "
                                         "50,000 grains or more, else one: granflow.kernels.threads); results "
                                         "are the same for any count",
                             integer=True, minimum=1, keyword="auto")


@attrs.frozen
class ExtraOutput:
    """One entry of ``output.extra``: a viewer output written beside the netCDF file as the run
    goes, frame for frame (``granflow export``'s formats)."""

    format: str = text(doc="a frames-only writer component name (ovito, vtk)")
    path: str = text(doc="the output file (its extension is added if missing)")


GRAIN_FIELDS = ("position", "velocity", "angular_velocity")
"""The per-grain frame fields a run may write (``output.fields``)."""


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
    fields: tuple = choices(GRAIN_FIELDS, GRAIN_FIELDS,
                            doc="the per-grain fields each frame writes, of those the run has (angular_velocity "
                                "when the grains rotate; a periodic cell's image counts go with position)")
    compression: int = number(0, doc="0: a netCDF-3 file (64-bit offset) whose every frame up to the last flush "
                                     "reads after a kill; 1-9: netCDF-4 (HDF5) with zlib at that level and the "
                                     "per-grain fields chunked a frame at a time, for large beds", integer=True,
                              minimum=0, maximum=9)
    grain_every: int = number(1, doc="write the per-grain fields on every this many frames (the frame's scalars, "
                                     "the heat flux's intervals, on every frame); above 1 it needs "
                                     "output.compression (netCDF-4 leaves the frames between unwritten)",
                              integer=True, minimum=1)

    LARGE_BED_KEYS = ("fields", "compression", "grain_every")
    """Keys left out of the dict at their defaults, so a config that does not set them has the dict
    (and run identity) it had before they existed."""

    def to_dict(self):
        from granflow.config.fields import unstructure_fields

        data = unstructure_fields(self)
        fields = attrs.fields_dict(OutputSection)
        for key in self.LARGE_BED_KEYS:
            if getattr(self, key) == fields[key].default:
                del data[key]
        return data


@attrs.frozen
class Config:
    """A whole validated run configuration."""

    run: RunSection
    cell: object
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
    def pair_types(self):
        """The pair types of this run: grain_grain and those of the cell's walls, in ``PAIR_TYPES``
        order (the config may give contacts for others; they are checked, not used)."""
        present = self.cell.pair_types()
        return tuple(pair for pair in PAIR_TYPES if pair == "grain_grain" or pair in present)

    @property
    def rotating(self):
        """Whether the grains rotate: some species pair of some pair type of the run has a
        tangential or rolling sub-model."""
        return any(contact.friction.active for pair in self.pair_types for contact in self.pair_models[pair].contacts)

    def to_dict(self):
        """The resolved config as plain data (defaults filled; calibrated damping not included).

        ``grains.inertia_factor`` is left out when no grain rotates and it has its default, so
        a frictionless config has the same dict (and run identity) as before rotation existed;
        so are ``output``'s large-bed keys at their defaults (``OutputSection.LARGE_BED_KEYS``)."""
        from granflow.config.fields import unstructure

        grains = self.grains.to_dict(with_inertia_factor=self.rotating or not self.grains.default_inertia)
        return {"run": unstructure(self.run), "cell": unstructure(self.cell), "grains": grains,
                "contacts": {pair: models.to_dict() for pair, models in self.pair_models.items()},
                "integrator": unstructure(self.integrator), "driver": unstructure(self.driver),
                "diagnostics": unstructure(self.diagnostics), "output": unstructure(self.output)}


@attrs.frozen
class _TopLevel:
    """Key check and parsing of the generic sections; contacts need the grain mass first."""

    run: RunSection = section(RunSection, doc="run control", required=True)
    cell: object = attrs.field(metadata={"parse": lambda value, path, registry: _cell(value, path, registry),
                                         "uses_registry": True, "doc": "the cell (granflow.cells; default type cylinder)"})
    grains: GrainsSection = attrs.field(metadata={"parse": grains_from_dict, "doc": "the grains: one species, or a "
                                                  "list of species (granflow.config.species)"})
    contacts: dict = attrs.field(metadata={"doc": "contact laws per pair type"})
    driver: object = component("driver", default=None, doc="base motion (required when the cell has a base)")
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
    present = top.cell.pair_types()
    contacts = _pair_models_from_dict(top.contacts, top.grains, present, registry)
    driver, run = _driver_and_gravity(top, present, registry)
    config = Config(run, top.cell, top.grains, contacts, driver, integrator, top.diagnostics, top.output)
    _check_consistency(config)
    return config


def _cell(value, path, registry):
    """The cell component of ``cell`` (a cylinder when its ``type`` is absent)."""
    from granflow.config.fields import build_component

    if isinstance(value, dict) and "type" not in value:
        value = {"type": "cylinder", **value}
    return build_component("cell", value, path, registry)


def _driver_and_gravity(top, present, registry):
    """The driver (a static base when the cell has none and the config gives no driver) and the
    run section with its gravity resolved (``DEFAULT_GRAVITY``, 0 in a cell periodic in z)."""
    from granflow.config.fields import build_component

    driver = top.driver
    if driver is None:
        if "grain_base" in present:
            raise ConfigError("driver", "missing (required: the cell has a base)")
        driver = build_component("driver", {"type": "static"}, "driver", registry)
    floorless = top.cell.periods[2] > 0.0
    gravity = top.run.gravity
    if gravity == "auto":
        gravity = 0.0 if floorless else DEFAULT_GRAVITY
    elif floorless and gravity != 0.0:
        raise ConfigError("run.gravity", f"must be 0 in a cell periodic in z (it has no floor), got {gravity!r}")
    return driver, attrs.evolve(top.run, gravity=gravity)


def _pair_models_from_dict(data, grains, present, registry):
    """{pair type: PairModels} of ``contacts``: grain_grain and the ``present`` surface pair types
    are required (null counts as left out), except grain_lid, which takes grain_wall's model when
    left out; a pair type the cell does not have may be given (it is checked, not used)."""
    if not isinstance(data, dict):
        raise ConfigError("contacts", f"must be a mapping of pair types, got {type(data).__name__}")
    for key in data:
        if key not in PAIR_TYPES:
            raise ConfigError(join("contacts", key), f"unknown pair type (known: {', '.join(PAIR_TYPES)})")
    data = {pair: model for pair, model in data.items() if model is not None}  # null: not given
    if "grain_lid" in present and "grain_lid" not in data and "grain_wall" in data:
        data["grain_lid"] = data["grain_wall"]
    models = {}
    for pair in PAIR_TYPES:
        if pair in data:
            models[pair] = pair_models_from_dict(data[pair], join("contacts", pair), pair, grains, registry)
        elif pair == "grain_grain" or pair in present:
            why = "the cell has a lid; it defaults to contacts.grain_wall" if pair == "grain_lid" else "required"
            raise ConfigError(join("contacts", pair), f"missing ({why})")
    return models


def _check_consistency(config):
    bounds = [(species.largest_radius, k) for k, species in enumerate(config.grains.species)
              if species.largest_radius is not None]
    if bounds:  # the grains' radii are known (or bounded): do they fit? (checked again on the drawn radii)
        largest, index = max(bounds)
        fixed = [species.radius for species in config.grains.species if isinstance(species.radius, float)]
        exact = len(fixed) == len(config.grains.species)  # then the pair cutoff is known too
        cutoff = 2.0 * largest + config.run.skin * min(fixed) if exact else 0.0
        config.cell.check(largest, cutoff, config.grains.key(index, "radius"))
    for k, diagnostic in enumerate(config.diagnostics):
        if diagnostic.needs_base and "grain_base" not in config.pair_types:
            raise ConfigError(join("diagnostics", str(k)), f"{diagnostic.name} observes the base; the cell has none")
    _check_fits(config.output.interval, "output.interval", config.run.duration, "run.duration")
    if config.output.grain_every > 1 and config.output.compression == 0:
        raise ConfigError("output.grain_every", f"{config.output.grain_every} needs output.compression 1-9: a netCDF-3 "
                                                "file stores every frame's per-grain fields whole")
    every = config.output.checkpoint_interval
    if every is not None and every < config.output.interval:
        raise ConfigError("output.checkpoint_interval", f"{every:g} s is shorter than output.interval = "
                                                        f"{config.output.interval:g} s (checkpoints follow frames)")
    if config.run.backend == "lammps":  # what LAMMPS cannot run is refused before anything runs
        from granflow.lammps.translate import check_translatable

        check_translatable(config)
    if config.run.dt == "auto":
        for pair, models in config.pair_models.items():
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

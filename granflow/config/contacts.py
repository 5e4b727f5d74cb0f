"""Contact models per pair type and per species pair (``contacts``).

A pair type's model (``contacts.<pair>``: a law, its damping or a restitution, sub-models)
applies to every species pair; ``contacts.<pair>.species`` maps a species pair (``small-large``,
unordered; one species name for grain_wall and grain_base) to a model of its own. A
restitution is calibrated per species pair, at that pair's effective mass and radius (from the
species' reference radii: a distribution's median). A material law's ``effective_modulus`` may
be left out: it is then mixed per species pair from the species' ``young_modulus`` and
``poisson_ratio`` (a wall and the base are rigid). An override is a whole model: its own law
type (grain_grain ``hertz``, say, but ``linear`` for small-large), its own tangential and
rolling sub-model types or none (a frictionless species pair among frictional ones), and its
parameters. The step kernels take a table of parameters per species pair and, where a pair
type's species pairs differ in law or sub-model types, dispatch on each row's variant
(``granflow.kernels.species_variants``).
"""
import attrs

from granflow.config.fields import component_dict, construct, join, unstructure_fields
from granflow.contact.friction import ContactFriction
from granflow.errors import ConfigError

SUBMODELS = {"tangential": "tangential_model", "rolling": "rolling_model"}
"""A pair type's optional sub-model sections (YAML key -> registry kind)."""
MATERIAL_PARAMETER = "effective_modulus"
"""The law parameter mixed from the species' materials when a config leaves it out."""


@attrs.frozen
class PairContact:
    """One contact model: a contact law, with its damping given or calibrated from a restitution,
    and its tangential and rolling sub-models (``friction``; none by default: frictionless)."""

    law: object
    restitution: float = None
    reference_velocity: float = None
    calibrated: bool = False
    friction: ContactFriction = ContactFriction()

    def to_dict(self):
        data = {"type": self.law.name, **unstructure_fields(self.law)}
        if self.calibrated:
            del data[self.law.damping_parameter]
        for key in ("restitution", "reference_velocity"):
            if getattr(self, key) is not None:
                data[key] = getattr(self, key)
        for key in SUBMODELS:  # absent sub-models add no key: a frictionless pair type's dict is unchanged
            model = getattr(self.friction, key)
            if model is not None:
                data[key] = component_dict(model)
        return data


@attrs.frozen
class SpeciesPair:
    """One species pair of a pair type: its species indices (one for a wall or the base), the
    effective radius (m) and mass (kg) of grains of their reference radii, its model and that
    model's key path (the pair type's, or its override's)."""

    species: tuple
    effective_radius: float
    effective_mass: float
    contact: PairContact
    path: str


@attrs.frozen
class PairModels:
    """One pair type's models: ``default`` (as written, calibrated at the first species pair),
    ``overrides`` {key as written: PairContact} and ``table``, a SpeciesPair per species pair in
    the kernels' order (grain_grain: index a S + b for species a, b, both orders; a wall or the
    base: index a); their models, in that order, are ``contacts``."""

    default: PairContact
    overrides: dict
    table: tuple

    @property
    def contacts(self):
        """The model of each species pair, in table order."""
        return [entry.contact for entry in self.table]

    def with_contact(self, contact):
        """The same species pairs, every one (and the default) with ``contact``."""
        return PairModels(contact, {}, tuple(attrs.evolve(entry, contact=contact) for entry in self.table))

    def to_dict(self):
        data = self.default.to_dict()
        if self.overrides:
            data["species"] = {key: contact.to_dict() for key, contact in self.overrides.items()}
        return data


def pair_effective(a, b):
    """The effective value a b / (a + b) of two grains' radii or masses (a / 2 for equal ones,
    exactly)."""
    return a / 2.0 if a == b else a * b / (a + b)


def species_pairs(pair, grains):
    """[(species indices, R_eff m, m_eff kg)] of a pair type, in table order."""
    species = grains.species
    if pair != "grain_grain":
        return [((a,), s.reference_radius, s.reference_mass) for a, s in enumerate(species)]
    return [((a, b), pair_effective(s.reference_radius, t.reference_radius),
             pair_effective(s.reference_mass, t.reference_mass))
            for a, s in enumerate(species) for b, t in enumerate(species)]


def pair_models_from_dict(data, path, pair, grains, registry=None):
    """The PairModels of pair type ``pair`` from its mapping at ``path``, for these grains."""
    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a mapping with a 'type' key, got {type(data).__name__} {data!r}")
    data = dict(data)
    overrides = _override_keys(data.pop("species", None) or {}, join(path, "species"), pair, grains)
    cache = {}

    def resolve(model, model_path, species, radius, mass):
        model = _with_material(model, model_path, species, grains, registry)
        key = (model_path, radius, mass, repr(model))
        if key not in cache:
            cache[key] = pair_contact_from_dict(model, model_path, mass, radius, registry)
        return cache[key]

    table = []
    for species, radius, mass in species_pairs(pair, grains):
        _, written, model_path = overrides.get(frozenset(species), (None, data, path))
        table.append(SpeciesPair(species, radius, mass, resolve(written, model_path, species, radius, mass), model_path))
    first = table[0]
    default = resolve(data, path, first.species, first.effective_radius, first.effective_mass)
    written = {key: table[_table_index(pair, species, grains)].contact for species, (key, _, _) in overrides.items()}
    return PairModels(default, written, tuple(table))


def _override_keys(data, path, pair, grains):
    """{frozenset of species indices: (key, model mapping, its key path)} of ``contacts.<pair>.species``."""
    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a mapping of species pairs to models, got {type(data).__name__}")
    names = grains.names
    if pair == "grain_grain":
        known = {f"{a}-{b}": frozenset((i, j)) for i, a in enumerate(names) for j, b in enumerate(names)}
        what = "a species pair 'a-b' of"
    else:
        known = {a: frozenset((i,)) for i, a in enumerate(names)}
        what = "a species among"
    found = {}
    for key, model in data.items():
        if key not in known:
            raise ConfigError(join(path, key), f"names an unknown species (must be {what}: {', '.join(names)})")
        if known[key] in found:
            raise ConfigError(join(path, key), f"the same species pair as {found[known[key]][2]}")
        found[known[key]] = (key, model, join(path, key))
    return found


def _table_index(pair, species, grains):
    indices = sorted(species)
    if pair != "grain_grain":
        return indices[0]
    a, b = (indices * 2)[:2]
    return a * len(grains.species) + b


def _with_material(model, path, species, grains, registry):
    """``model`` with ``effective_modulus`` mixed from the species' materials when its law has
    that parameter and the model leaves it out."""
    from granflow.config.fields import component_class

    law_cls = component_class("contact_law", model, path, registry)
    if MATERIAL_PARAMETER not in law_cls.parameter_names() or MATERIAL_PARAMETER in model:
        return model
    from granflow.contact.material import effective_modulus

    materials = []
    for index in species:
        for key in ("young_modulus", "poisson_ratio"):
            if getattr(grains.species[index], key) is None:
                raise ConfigError(join(path, MATERIAL_PARAMETER), f"missing, and species "
                                  f"{grains.species[index].name!r} has no {key} to mix it from")
        materials += [grains.species[index].young_modulus, grains.species[index].poisson_ratio]
    return {**model, MATERIAL_PARAMETER: effective_modulus(*materials)}


def pair_contact_from_dict(data, path, effective_mass, effective_radius, registry=None):
    """A PairContact from ``{type, <law parameters>, [restitution, reference_velocity],
    [tangential: {type, <parameters>}], [rolling: {type, <parameters>}]}``, a restitution
    calibrated at ``effective_mass`` (kg) and ``effective_radius`` (m); the law and the
    sub-models looked up in ``registry`` (default: the global one)."""
    from granflow.config.fields import build_component, component_class
    from granflow.contact.calibration import calibrate_cached

    law_cls = component_class("contact_law", data, path, registry)
    law_data = dict(data)
    restitution = _pop_number(law_data, "restitution", path, minimum=0, maximum=1, exclusive_minimum=True)
    reference_velocity = _pop_number(law_data, "reference_velocity", path, minimum=0, exclusive_minimum=True)
    friction = _friction_from_dict(law_data, path, registry)
    if restitution is None:
        law = build_component("contact_law", law_data, path, registry)
        return PairContact(law, None, reference_velocity, False, friction)
    if reference_velocity is None:
        raise ConfigError(join(path, "reference_velocity"), "missing (required with restitution)")
    damping = law_cls.damping_parameter
    if damping is None:
        raise ConfigError(join(path, "restitution"), f"contact law {law_cls.name!r} has no damping to calibrate")
    if damping in law_data:
        raise ConfigError(join(path, damping), "give either damping or restitution, not both")
    probe = build_component("contact_law", {**law_data, damping: 0.0}, path, registry)
    try:
        value = calibrate_cached(probe, restitution, reference_velocity, effective_mass,
                                 effective_radius=effective_radius)
    except ConfigError as exc:
        raise exc.under(path) from None
    return PairContact(construct(type(probe), {**unstructure_fields(probe), damping: value}, path),
                       restitution, reference_velocity, True, friction)


def _friction_from_dict(data, path, registry):
    """The ContactFriction of a pair type's ``tangential`` and ``rolling`` sections, popped from
    ``data`` (absent or null: none)."""
    from granflow.config.fields import build_component

    models = {}
    for key, kind in SUBMODELS.items():
        value = data.pop(key, None)
        models[key] = None if value is None else build_component(kind, value, join(path, key), registry)
    return ContactFriction(**models)


def _pop_number(data, key, path, **bounds):
    from granflow.config.fields import parse_number

    if key not in data:
        return None
    return parse_number(data.pop(key), join(path, key), **bounds)

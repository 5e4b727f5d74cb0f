"""Validated config fields and the structurer that turns YAML mappings into attrs objects.

Every field of a config class is declared with one of the helpers below; each attaches a
``parse`` function (value, key path) -> value to the field's metadata, or (value, key path,
registry) -> value with ``uses_registry: True`` when it builds components (so that a config is
parsed against the registry it is given, not only the global one). ``structure`` walks a
mapping against a class: unknown keys, missing required keys, wrong types, non-finite or
out-of-range values all raise ``ConfigError`` naming the full dotted key path. (A hand-written
structurer rather than cattrs: it gives one precise line per error, validators included.)
"""
import math

import attrs

from granflow.errors import ConfigError, InputError


def join(path, key):
    """Dotted key path ``path.key`` (``key`` alone at the top level)."""
    return f"{path}.{key}" if path else str(key)


def structure(cls, data, path="", registry=None):
    """An instance of attrs class ``cls`` from mapping ``data`` found at key path ``path``;
    component names are looked up in ``registry`` (default: the global one)."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a mapping, got {_describe(data)}")
    fields = {f.alias: f for f in attrs.fields(cls) if f.init}
    for key in data:
        if key not in fields:
            raise ConfigError(join(path, key), f"unknown key (known: {', '.join(fields)})")
    kwargs = {}
    for key, field in fields.items():
        if key in data:
            kwargs[key] = _parse(field, data[key], join(path, key), registry)
        elif field.default is attrs.NOTHING:
            raise ConfigError(join(path, key), "missing (required)")
    return construct(cls, kwargs, path)


def _parse(field, value, path, registry):
    """``value`` parsed by the field's ``parse`` metadata (given the registry if it declares
    ``uses_registry``), or as it is when the field has none."""
    parse = field.metadata.get("parse")
    if parse is None:
        return value
    return parse(value, path, registry) if field.metadata.get("uses_registry") else parse(value, path)


def construct(cls, kwargs, path):
    """``cls(**kwargs)`` with validator errors re-raised under ``path``: a ConfigError, or the
    ValueError/TypeError of an attrs validator (it names its attribute)."""
    try:
        return cls(**kwargs)
    except ConfigError as exc:
        raise exc.under(path) if path else exc from None
    except (ValueError, TypeError) as exc:
        attribute = exc.args[1] if len(exc.args) > 1 else None
        if not isinstance(attribute, attrs.Attribute):
            raise
        message = str(exc.args[0]).removeprefix(f"'{attribute.name}' ")
        raise ConfigError(join(path, attribute.alias), message) from None


def unstructure(obj):
    """The plain-data (YAML-able) form of a config object, defaults included."""
    if hasattr(obj, "to_dict"):
        return obj.to_dict()
    if attrs.has(type(obj)) and isinstance(getattr(type(obj), "name", None), str):
        return component_dict(obj)
    if attrs.has(type(obj)):
        return {f.alias: unstructure(getattr(obj, f.name)) for f in attrs.fields(type(obj)) if f.init}
    if isinstance(obj, (list, tuple)):
        return [unstructure(item) for item in obj]
    return obj


def _describe(value):
    return f"{type(value).__name__} {value!r}"


def _range_text(minimum, maximum, exclusive_minimum, exclusive_maximum):
    if minimum is not None and maximum is not None:
        return f"must be in {'(' if exclusive_minimum else '['}{minimum}, {maximum}{')' if exclusive_maximum else ']'}"
    if minimum is not None:
        return f"must be {'>' if exclusive_minimum else '>='} {minimum}"
    return f"must be {'<' if exclusive_maximum else '<='} {maximum}"


def parse_number(value, path, minimum=None, maximum=None, exclusive_minimum=False, exclusive_maximum=False,
                 integer=False):
    """A finite int/float within the bounds; ConfigError naming ``path`` otherwise."""
    wanted = "an integer" if integer else "a number"
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (integer and not float(value).is_integer()):
        raise ConfigError(path, f"must be {wanted}, got {_describe(value)}")
    if not math.isfinite(value):
        raise ConfigError(path, f"must be finite, got {value!r}")
    value = int(value) if integer else float(value)
    too_low = minimum is not None and (value <= minimum if exclusive_minimum else value < minimum)
    too_high = maximum is not None and (value >= maximum if exclusive_maximum else value > maximum)
    if too_low or too_high:
        raise ConfigError(path, f"{_range_text(minimum, maximum, exclusive_minimum, exclusive_maximum)}, got {value!r}")
    return value


def number(default=attrs.NOTHING, *, doc, integer=False, minimum=None, maximum=None,
           exclusive_minimum=False, exclusive_maximum=False, optional=False, keyword=None):
    """A numeric field (``optional``: may be null/absent; ``keyword``: a string also allowed)."""

    def parse(value, path):
        if value is None and optional:
            return None
        if keyword is not None and value == keyword:
            return value
        try:
            return parse_number(value, path, minimum, maximum, exclusive_minimum, exclusive_maximum, integer)
        except ConfigError as exc:
            if keyword is not None and not isinstance(value, (int, float)):
                raise ConfigError(path, f"must be {keyword!r} or a number, got {_describe(value)}") from None
            raise exc from None

    return attrs.field(default=default, metadata={"parse": parse, "doc": doc})


def choice(options, default=attrs.NOTHING, *, doc):
    """A string field restricted to ``options``."""

    def parse(value, path):
        if value not in options:
            raise ConfigError(path, f"must be one of {', '.join(map(repr, options))}, got {value!r}")
        return value

    return attrs.field(default=default, metadata={"parse": parse, "doc": doc})


def choices(options, default=attrs.NOTHING, *, doc):
    """A list field of distinct strings, each one of ``options`` (a tuple in the config)."""

    def parse(value, path):
        if not isinstance(value, (list, tuple)) or not value:
            raise ConfigError(path, f"must be a non-empty list of {', '.join(map(repr, options))}, got {_describe(value)}")
        for k, item in enumerate(value):
            if item not in options:
                raise ConfigError(f"{path}.{k}", f"must be one of {', '.join(map(repr, options))}, got {item!r}")
            if item in value[:k]:
                raise ConfigError(f"{path}.{k}", f"{item!r} is listed twice")
        return tuple(value)

    return attrs.field(default=default, metadata={"parse": parse, "doc": doc})


def boolean(default=attrs.NOTHING, *, doc):
    """A true/false field (YAML booleans only: 0, 1 and strings are rejected)."""

    def parse(value, path):
        if not isinstance(value, bool):
            raise ConfigError(path, f"must be true or false, got {value!r}")
        return value

    return attrs.field(default=default, metadata={"parse": parse, "doc": doc})


def text(default=attrs.NOTHING, *, doc, optional=False):
    """A non-empty string field."""

    def parse(value, path):
        if value is None and optional:
            return None
        if not isinstance(value, str) or not value:
            raise ConfigError(path, f"must be a non-empty string, got {_describe(value)}")
        return value

    return attrs.field(default=default, metadata={"parse": parse, "doc": doc})


def section(cls, *, doc, required=False):
    """A nested section structured as ``cls``."""
    default = attrs.NOTHING if required else attrs.Factory(lambda: structure(cls, {}, ""))
    return attrs.field(default=default, metadata={"parse": lambda value, path, registry: structure(
        cls, value, path, registry), "uses_registry": True, "doc": doc})


def build_component(kind, data, path, registry=None):
    """A component instance from ``{type: name, <its parameters>}`` at key path ``path``, its
    class looked up in ``registry`` (default: the global one)."""
    cls = component_class(kind, data, path, registry)
    return structure(cls, {k: v for k, v in data.items() if k != "type"}, path, registry)


def component_class(kind, data, path, registry=None):
    """The class named by ``data['type']`` in ``registry`` (default: the global one);
    ConfigError at ``path.type`` otherwise."""
    from granflow.registry import get_registry

    if not isinstance(data, dict):
        raise ConfigError(path, f"must be a mapping with a 'type' key, got {_describe(data)}")
    if "type" not in data:
        raise ConfigError(join(path, "type"), "missing (required)")
    try:
        return (registry or get_registry()).get(kind, data["type"])
    except InputError as exc:
        raise ConfigError(join(path, "type"), str(exc)) from None


def component_dict(obj):
    """``{type: name, <parameters>}`` for a component instance (the inverse of build_component)."""
    return {"type": obj.name, **unstructure_fields(obj)}


def unstructure_fields(obj):
    """The init fields of an attrs object by YAML key."""
    return {f.alias: unstructure(getattr(obj, f.name)) for f in attrs.fields(type(obj)) if f.init}


def component(kind, default=attrs.NOTHING, *, doc):
    """A field holding one component (``{type: ..., parameters}``); null when its default is None
    (the component is optional)."""

    def parse(value, path, registry):
        return None if value is None and default is None else build_component(kind, value, path, registry)

    return attrs.field(default=default, metadata={"parse": parse, "uses_registry": True, "doc": doc})


def component_list(kind, *, doc):
    """A field holding a list of components."""
    return _list_field(lambda item, path, registry: build_component(kind, item, path, registry), doc)


def section_list(cls, *, doc):
    """A field holding a list of sections, each structured as ``cls``."""
    return _list_field(lambda item, path, registry: structure(cls, item, path, registry), doc)


def _list_field(build, doc):
    """A list field whose items are built by ``build(item, key path, registry)``; empty by default."""

    def parse(value, path, registry):
        if value is None:
            return ()
        if not isinstance(value, list):
            raise ConfigError(path, f"must be a list, got {_describe(value)}")
        return tuple(build(item, join(path, i), registry) for i, item in enumerate(value))

    return attrs.field(default=(), metadata={"parse": parse, "uses_registry": True, "doc": doc})
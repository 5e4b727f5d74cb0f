"""YAML reading, ``--set`` overrides and the one entry point ``load_config``."""
import re

import yaml

from granflow.config.schema import config_from_dict
from granflow.errors import ConfigError, InputError


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads YAML 1.2 floats: ``1.47e7`` and ``1e-3`` are numbers, not strings."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                |[-+]?\.(?:inf|Inf|INF)
                |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))


def parse_yaml(text, source):
    """Plain data from YAML text; InputError naming ``source`` and the line on a syntax error."""
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(f"{source}:{where}: invalid YAML: {problem}") from None


def read_yaml(path):
    """Plain data from a YAML file; InputError naming the file if it is missing, not text or broken."""
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as exc:
        raise InputError(f"{path}: cannot read config: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not a YAML text file (byte {exc.start} is not UTF-8)") from None
    return parse_yaml(text, path)


def apply_override(data, assignment):
    """Set ``dotted.key=value`` in nested plain data (value parsed as YAML; list items by index or
    by the ``name`` of a mapping item; spaces around the key, its parts and the value are ignored)."""
    key, sep, raw = assignment.partition("=")
    parts = [part.strip() for part in key.split(".")]
    key = ".".join(parts)
    if not sep or not all(parts):
        raise InputError(f"--set {assignment!r}: expected dotted.key=value")
    value = parse_yaml(raw.strip(), f"--set {key}")
    node = data
    for depth, part in enumerate(parts[:-1]):
        node = _child(node, part, ".".join(parts[: depth + 1]))
    last = parts[-1]
    if isinstance(node, list):
        node[_index(node, last, key)] = value
    elif isinstance(node, dict):
        node[last] = value
    else:
        raise ConfigError(".".join(parts[:-1]), f"is not a section, cannot set {last!r}")
    return data


def _child(node, part, path):
    if isinstance(node, dict):
        return node.setdefault(part, {})
    if isinstance(node, list):
        return node[_index(node, part, path)]
    raise ConfigError(path.rpartition(".")[0], f"is not a section, cannot set {part!r}")


def _index(node, part, path):
    """The index of list item ``part``: a position, or the ``name`` of a mapping in the list (a
    species: ``grains.large.radius``)."""
    if part.isdigit() and int(part) < len(node):
        return int(part)
    named = [k for k, item in enumerate(node) if isinstance(item, dict) and item.get("name") == part]
    if not named:
        raise ConfigError(path, f"no list item {part!r} (the list has {len(node)})")
    return named[0]


def load_config(path, overrides=(), registry=None):
    """A validated Config from a YAML file and ``dotted.key=value`` overrides, its components
    looked up in ``registry`` (a ``granflow.registry.Registry``; default: the global one)."""
    return config_from_dict(read_overridden(path, overrides, "config"), registry)


def read_overridden(path, overrides, what):
    """The plain mapping of the YAML file ``path`` (a ``what``: config, study) with the
    ``dotted.key=value`` ``overrides`` applied in order; InputError if it is not a mapping."""
    data = read_yaml(path)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise InputError(f"{path}: the {what} must be a mapping of sections, got {type(data).__name__}")
    for assignment in overrides:
        apply_override(data, assignment)
    return data

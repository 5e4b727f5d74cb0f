"""The plugin manager and the component registry.

Built-in components are registered by ``granflow.builtin_plugin`` through the same hooks as the
plugins found in the entry-point group ``granflow.plugins``. A plugin that fails to import, a
component registered twice under one name, or a class of the wrong base is an error.
"""
import functools
from importlib.metadata import entry_points

import attrs
import pluggy

from granflow import hookspecs
from granflow.errors import PluginError

ENTRY_POINT_GROUP = "granflow.plugins"
DEFAULT_PLUGINS = ("granflow.builtin_plugin",)

KINDS = {
    # kind: (registration hook, base class import path, words used in messages)
    "contact_law": ("granflow_contact_laws", "granflow.contact:ContactLaw", "contact law"),
    "tangential_model": ("granflow_tangential_models", "granflow.contact:TangentialModel", "tangential model"),
    "rolling_model": ("granflow_rolling_models", "granflow.contact:RollingModel", "rolling model"),
    "integrator": ("granflow_integrators", "granflow.integrate:Integrator", "integrator"),
    "driver": ("granflow_drivers", "granflow.drive:Driver", "driver"),
    "cell": ("granflow_cells", "granflow.cells:Cell", "cell"),
    "diagnostic": ("granflow_diagnostics", "granflow.diagnostics:Diagnostic", "diagnostic"),
    "writer": ("granflow_writers", "granflow.io:Writer", "writer"),
}


@attrs.frozen
class Component:
    """One registered component: its kind, name, class and the distribution it came from."""

    kind: str
    name: str
    cls: type
    source: str


class Registry:
    """Components by kind and name, built from every registered plugin."""

    def __init__(self, plugin_manager, sources):
        self.plugin_manager = plugin_manager
        self._components = {kind: {} for kind in KINDS}
        for kind, (hook_name, base_path, words) in KINDS.items():
            base = _import_object(base_path)
            for impl in getattr(plugin_manager.hook, hook_name).get_hookimpls():
                source = sources.get(impl.plugin_name, impl.plugin_name)
                for cls in impl.function() or ():
                    self._add(Component(kind, getattr(cls, "name", None), cls, source), base, words)

    def _add(self, component, base, words):
        cls = component.cls
        if not (isinstance(cls, type) and issubclass(cls, base)):
            raise PluginError(f"plugin {component.source!r} registered {cls!r} as a {words}, "
                              f"but it is not a subclass of {base.__module__}.{base.__name__}")
        if not isinstance(component.name, str) or not component.name.isidentifier():
            raise PluginError(f"plugin {component.source!r}: {words} {cls.__name__} has no valid `name`")
        known = self._components[component.kind]
        if component.name in known:
            raise PluginError(f"duplicate {words} name {component.name!r}: from {known[component.name].source!r} "
                              f"and from {component.source!r}")
        known[component.name] = component

    def names(self, kind):
        """Registered names of one kind, sorted."""
        return sorted(self._components[kind])

    def components(self, kind):
        """Registered components of one kind, sorted by name."""
        return [self._components[kind][name] for name in self.names(kind)]

    def get(self, kind, name):
        """The class registered as ``name``; an InputError naming the known ones otherwise."""
        from granflow.errors import InputError

        try:
            return self._components[kind][name].cls
        except (KeyError, TypeError):
            words = KINDS[kind][2]
            raise InputError(f"unknown {words} {name!r} (known: {', '.join(self.names(kind))})") from None

    def call(self, hook_name, **kwargs):
        """Call a lifecycle hook on every plugin."""
        return getattr(self.plugin_manager.hook, hook_name)(**kwargs)


def build_registry(extra_plugins=()):
    """A fresh registry: built-ins, then entry points, then ``extra_plugins`` (module objects)."""
    pm = pluggy.PluginManager("granflow")
    pm.add_hookspecs(hookspecs)
    sources = {}
    for module_name in DEFAULT_PLUGINS:
        pm.register(_import_object(module_name), name=module_name)
        sources[module_name] = "granflow"
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        dist = ep.dist.name if ep.dist is not None else "?"
        try:
            module = ep.load()
        except Exception as exc:  # any failure of third-party code is reported the same way
            raise PluginError(f"plugin {ep.name!r} (entry point {ep.value!r} in group {ENTRY_POINT_GROUP!r}, "
                              f"package {dist!r}) failed to import: {type(exc).__name__}: {exc}") from None
        if pm.is_registered(module):
            continue
        pm.register(module, name=ep.name)
        sources[ep.name] = dist
    for module in extra_plugins:
        pm.register(module)
        sources[pm.get_name(module)] = getattr(module, "__name__", "?")
    return Registry(pm, sources)


@functools.lru_cache(maxsize=None)
def get_registry():
    """The process-wide registry (built on first use)."""
    return build_registry()


def _import_object(path):
    import importlib

    module_name, _, attr = path.partition(":")
    module = importlib.import_module(module_name)
    return getattr(module, attr) if attr else module

"""granflow: a pluggable discrete-element framework for vibrated granular beds.

Public API: ``load_config``, ``Simulation``, ``run``, ``impact``, ``calibrate``, ``single_particle``
and ``phase_map`` (the paper's single-grain analysis, ``granflow.analysis.single_particle``),
``hookimpl``.
"""
from granflow._version import __version__
from granflow.hookspecs import hookimpl


def impact(law, velocity, effective_mass, integrator="velocity_verlet", dt=None, effective_radius=None,
           **parameters):
    """Integrate one collision; see ``granflow.contact.impact.impact`` (head-on) and
    ``granflow.contact.oblique_impact.oblique_impact`` (oblique or with sub-models).

    ``law`` is a ContactLaw instance, or a registered name/class with its ``parameters`` given
    as keywords (``impact(law="hertz", velocity=0.54, effective_mass=6.74e-6, stiffness=1.47e7)``).
    ``effective_radius`` R_eff (m) is for a law written per unit size (one that declares it,
    e.g. ``hertz_material``); the others ignore it.
    The keywords of an oblique impact (``granflow.contact.impact.OBLIQUE_KEYWORDS``:
    ``tangential_velocity`` (m/s), ``angular_velocity`` (rad/s), ``tangential``, ``rolling``
    (sub-model instances or YAML mappings), ``radius``, ``inertia_factor``, ``pair``,
    ``backend``) are taken out first; then the result also gives the outgoing tangential velocity,
    spin and tangential restitution.
    """
    from granflow.contact.impact import OBLIQUE_KEYWORDS
    from granflow.contact.impact import impact as _impact

    oblique = {name: parameters.pop(name) for name in OBLIQUE_KEYWORDS if name in parameters}
    law = _law_instance(law, parameters)
    if not oblique:
        return _impact(law, velocity, effective_mass, integrator=integrator, dt=dt, effective_radius=effective_radius)
    from granflow.contact.oblique_impact import oblique_impact

    return oblique_impact(law, velocity, effective_mass, integrator=integrator, dt=dt,
                          effective_radius=effective_radius, **oblique)


def calibrate(law, restitution, velocity, effective_mass, integrator="velocity_verlet", effective_radius=None,
              **parameters):
    """The damping giving ``restitution`` at ``velocity`` (m/s) for ``effective_mass`` (kg) and,
    for a law that declares it, ``effective_radius`` (m); see ``granflow.contact.calibration``."""
    from granflow.contact.calibration import calibrate as _calibrate

    return _calibrate(law, restitution, velocity, effective_mass, integrator=integrator,
                      effective_radius=effective_radius, **parameters)


def load_config(path, overrides=(), registry=None):
    """Read, override (``"dotted.key=value"`` strings) and validate a YAML config file, its
    component names looked up in ``registry`` (default: the global registry of installed plugins)."""
    from granflow.config import load_config as _load

    return _load(path, overrides, registry)


def run(config, output=None, progress=None):
    """Run a config (a path or a loaded Config) and return its summary dict."""
    from granflow.simulation import Simulation

    if not hasattr(config, "run"):
        config = load_config(config)
    return Simulation(config).run(output=output, progress=progress)


def __dir__():
    """The module's names, with the lazily imported ones (so ``help(granflow)`` shows them)."""
    return sorted({*globals(), *__all__})


_LAZY = {"Simulation": "granflow.simulation", "single_particle": "granflow.analysis.single_particle",
         "phase_map": "granflow.analysis.single_particle"}
"""Public names imported on first use (``import granflow`` stays light), by module."""


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'granflow' has no attribute {name!r}")


def _law_instance(law, parameters):
    from granflow.contact import ContactLaw

    if isinstance(law, ContactLaw):
        return law.with_parameters(**parameters) if parameters else law
    if isinstance(law, str):
        from granflow.registry import get_registry

        law = get_registry().get("contact_law", law)
    return law(**parameters)


__all__ = ["__version__", "hookimpl", "impact", "calibrate", "load_config", "run", "Simulation", "single_particle",
           "phase_map"]

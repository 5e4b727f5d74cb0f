"""Damping calibration: the damping that gives a target restitution at one impact speed."""
import functools

from granflow.contact.impact import contact_time, impact_scales, integrate_impact
from granflow.errors import ConfigError

_EXPANSIONS = 60


def calibrate(law, restitution, velocity, effective_mass, integrator="velocity_verlet", effective_radius=None,
              **parameters):
    """The value of ``law``'s damping parameter for which a binary impact at ``velocity`` (m/s)
    with ``effective_mass`` (kg) and, for a law that declares it, ``effective_radius`` R_eff (m)
    has coefficient of restitution ``restitution``.

    ``law`` is a ContactLaw class, an instance, or a registered name; ``parameters`` are the law's
    other parameters (e.g. ``stiffness=1.47e7``). The restitution is measured by ``impact`` with
    the production integrator, and the damping found by Brent's method to |Δe| < 1e-7.
    """
    velocity, effective_mass, effective_radius = impact_scales(velocity, effective_mass, effective_radius)
    law_cls = _law_class(law)
    if "effective_radius" not in law_cls.geometry_names():
        effective_radius = None  # unused by the law
    name = law_cls.damping_parameter
    if name is None:
        raise ConfigError("restitution", f"contact law {law_cls.name!r} has no damping parameter to calibrate")
    if not 0.0 < restitution <= 1.0:
        raise ConfigError("restitution", f"must be in (0, 1], got {restitution!r}")
    if not isinstance(law, type) and not isinstance(law, str):
        parameters = {**{k: getattr(law, k) for k in law.parameter_names()}, **parameters}
    parameters.pop(name, None)
    if restitution == 1.0:
        return 0.0
    from scipy.optimize import brentq  # imported on use (~0.5 s): cached calibrations skip it

    def excess(damping):
        trial = law_cls(**parameters, **{name: damping})
        dt = contact_time(trial, effective_mass, velocity, effective_radius) / 100.0
        return (integrate_impact(trial, velocity, effective_mass, integrator, dt, effective_radius).restitution
                - restitution)

    upper = _initial_damping_scale(law_cls, parameters, name, velocity, effective_mass, effective_radius)
    for _ in range(_EXPANSIONS):
        if excess(upper) < 0.0:
            return brentq(excess, 0.0, upper, xtol=1e-14, rtol=1e-12)
        upper *= 2.0
    raise ConfigError("restitution", f"no damping of law {law_cls.name!r} reaches e = {restitution} at {velocity} m/s")


def _initial_damping_scale(law_cls, parameters, name, velocity, effective_mass, effective_radius=None):
    """A damping that dissipates a fair share of the impact energy: m_eff / t_c in the law's
    units times the overlap-dependence the law's damping term carries (found by one trial)."""
    probe = law_cls(**parameters, **{name: 0.0})
    t_c = contact_time(probe, effective_mass, velocity, effective_radius)
    overlap = velocity * t_c / 3.0
    unit_damping = law_cls(**parameters, **{name: 1.0})
    geometry = effective_radius, effective_mass
    per_unit = unit_damping.force(overlap, velocity, *geometry) - probe.force(overlap, velocity, *geometry)
    return 0.5 * effective_mass * velocity / t_c / per_unit


def _cache_fields(law, restitution, velocity, effective_mass, effective_radius):
    """The key of a calibration in the on-disk cache; it names R_eff (m) only when it is not
    None, so the keys of laws without it are those they always had."""
    from granflow import cache
    from granflow.contact import impact as impact_module
    from granflow.integrate import verlet

    fields = {"law": f"{type(law).__module__}.{type(law).__qualname__}",
              "parameters": [repr(value) for value in law.parameters()], "restitution": repr(restitution),
              "velocity": repr(velocity), "effective_mass": repr(effective_mass),
              "source": cache.source_digest(type(law), impact_module, verlet, calibrate, _initial_damping_scale)}
    if effective_radius is not None:
        fields["effective_radius"] = repr(effective_radius)
    return fields


def _law_class(law):
    if isinstance(law, str):
        from granflow.registry import get_registry

        return get_registry().get("contact_law", law)
    return law if isinstance(law, type) else type(law)


@functools.lru_cache(maxsize=256)
def calibrate_cached(law, restitution, velocity, effective_mass, effective_radius=None):
    """``calibrate`` for a law instance (its damping ignored), memoised in the process and on
    disk (``granflow.cache``, keyed on the law's parameters, the impact's m_eff (kg), v (m/s)
    and, for a law that declares it, R_eff (m), and the source of the law, the impact model and
    the integrator): sweeps, repeated config loads and later runs calibrate each distinct pair
    type once."""
    from granflow import cache

    if "effective_radius" not in law.geometry_names():
        effective_radius = None  # unused by the law, and not in its key
    return cache.cached_float("calibration", _cache_fields(law, restitution, velocity, effective_mass, effective_radius),
                              lambda: calibrate(law, restitution, velocity, effective_mass,
                                                effective_radius=effective_radius))

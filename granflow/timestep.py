"""Time-step selection: ``dt: auto``, the too-large-step warning and the unresolved-damping error.

The time scales a step must resolve are each pair type's contact time and, for a pair type with
tangential or rolling sub-models, each sub-model's ``time_scale`` (``granflow.contact.submodel``:
the spring's half period and the dashpot's relaxation time at the pair type's impact) for the
motion the sub-model acts on, of mobility (1/kg)

- tangential: Σ (1 + 1/f_k)/m_k over the two grains (one against a wall or the base), the
  slip of the contact points of spheres of I = f m r² (``inertia_factor``): (1 + 1/f)/m_eff;
- rolling: R_eff² (1/I_i + 1/I_j): 1/(2 f m) between equal grains (R_eff = r/2), 1/(f m)
  against a wall or the base (R_eff = r, the wall does not turn).

Every species pair of every pair type counts, with the effective radius and mass of its
species' reference grains (``granflow.config.contacts.SpeciesPair``).
"""
import warnings

import numpy as np

from granflow.errors import ConfigError

AUTO_FRACTION = 100
"""``dt: auto`` is the shortest time scale (pair-type contact times, sub-model time scales) divided by this."""
WARN_FRACTION = 20
"""A given dt above (shortest time scale) / WARN_FRACTION draws a warning."""


def _reference_velocity(config, contact):
    """The impact speed (m/s) a model's time scales are estimated at."""
    return contact.reference_velocity or config.driver.peak_velocity or 1.0


def species_pairs(config):
    """(pair type, SpeciesPair) of every distinct species pair of every pair type of the run (a
    grain–grain pair once, not in both orders)."""
    return [(pair, entry) for pair in config.pair_types for entry in config.pair_models[pair].table
            if list(entry.species) == sorted(entry.species)]


def describe(config, pair, entry):
    """A pair type, with its species pair's names when the bed has several species."""
    if len(config.grains.species) == 1:
        return pair
    return f"{pair} ({'-'.join(config.grains.species[k].name for k in entry.species)})"


def shortest_contact_time(config):
    """(t_c in s, description) of the stiffest species pair of any pair type at its reference velocity."""
    from granflow.contact.impact import contact_time

    times = []
    for pair, entry in species_pairs(config):
        try:
            t_c = contact_time(entry.contact.law, entry.effective_mass, _reference_velocity(config, entry.contact),
                               entry.effective_radius)
        except ConfigError as exc:
            raise exc.under(entry.path) from None
        times.append((t_c, describe(config, pair, entry)))
    return min(times)


def submodel_mobility(config, pair, entry, kind):
    """The inverse inertia (1/kg) of the motion a species pair's ``kind`` ("tangential" or
    "rolling") sub-model acts on (module docstring), from its species' reference grains."""
    grains = [config.grains.species[k] for k in entry.species]
    inertia = [g.inertia_factor * g.reference_mass * g.reference_radius**2 for g in grains]
    if kind == "tangential":
        return sum((1.0 + 1.0 / g.inertia_factor) / g.reference_mass for g in grains) if pair == "grain_grain" \
            else (1.0 + 1.0 / grains[0].inertia_factor) / entry.effective_mass
    return entry.effective_radius ** 2 * sum(1.0 / i for i in inertia)  # a wall or the base does not turn


def submodel_time_scales(config):
    """[(time scale in s, pair type, "tangential" or "rolling")] of every sub-model of every
    species pair at its reference velocity (empty for a frictionless config)."""
    return [(scale, pair, kind) for scale, pair, kind, _ in _described_submodel_scales(config)]


def _described_submodel_scales(config):
    """``submodel_time_scales`` with each scale's description (pair type, species, sub-model)."""
    scales = []
    for pair, entry in species_pairs(config):
        contact = entry.contact
        for kind in ("tangential", "rolling"):
            model = getattr(contact.friction, kind)
            if model is None:
                continue
            try:
                scale = model.time_scale(contact.law, entry.effective_mass, entry.effective_radius,
                                         _reference_velocity(config, contact),
                                         submodel_mobility(config, pair, entry, kind))
            except ConfigError as exc:
                raise exc.under(f"{entry.path}.{kind}") from None
            scales.append((float(scale), pair, kind, f"{describe(config, pair, entry)} {kind} model {model.name!r}"))
    return scales


def shortest_time_scale(config):
    """(time in s, description) of the shortest time scale a step must resolve: the contact time
    of the stiffest pair type, or a sub-model's time scale if shorter (module docstring)."""
    t_c, what = shortest_contact_time(config)
    shortest = (t_c, f"{what} contact time")
    for scale, _, _, what in _described_submodel_scales(config):
        if scale < shortest[0]:
            shortest = (scale, f"{what} time scale")
    return shortest


def resolve_time_step(config):
    """The run's dt in s: 1/100 of the shortest time scale for ``auto`` (the shortest contact
    time, or a sub-model's time scale if shorter), else the given value (warned if above 1/20 of it).

    A ConfigError naming the pair type's damping (or its restitution, when calibrated) if dt is
    longer than that damping's time scale (``granflow.contact.impact.unresolved_damping``), or
    naming output.interval if that is shorter than dt."""
    shortest, what = shortest_time_scale(config)
    if config.run.dt == "auto":
        dt = shortest / AUTO_FRACTION
    else:
        dt = float(config.run.dt)
        if dt > shortest / WARN_FRACTION:
            warnings.warn(f"run.dt = {dt:g} s exceeds 1/{WARN_FRACTION} of the {what} ({shortest:.3g} s); "
                          f"results may be inaccurate (dt: auto gives {shortest / AUTO_FRACTION:.3g} s)",
                          stacklevel=2)
    _check_damping(config, dt)
    if config.output.interval < dt:
        raise ConfigError("output.interval", f"{config.output.interval:g} s is shorter than the time step ({dt:.3g} s)")
    return dt


def _check_damping(config, dt):
    from granflow.contact.impact import unresolved_damping

    for _, entry in species_pairs(config):
        contact = entry.contact
        key = "restitution" if contact.calibrated else contact.law.damping_parameter
        remedy = "raise the restitution, or lower run.dt" if contact.calibrated else "lower the damping, or run.dt"
        unresolved = unresolved_damping(contact.law, entry.effective_mass, _reference_velocity(config, contact),
                                        dt, remedy, entry.effective_radius)
        if unresolved:
            raise ConfigError(entry.path + (f".{key}" if key else ""), unresolved)


def step_end_times(first_step, count, dt):
    """The times (s) at the end of ``count`` steps from step ``first_step``: (k + 1) dt, computed
    as k dt + dt, the way the integrators form t + dt (so both backends see the same base motion)."""
    return (first_step + np.arange(count)) * dt + dt

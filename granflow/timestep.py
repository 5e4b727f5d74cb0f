"""Time-step selection: ``dt: auto`` and the too-large-step warning."""
import warnings

import numpy as np

from granflow.config.schema import PAIR_TYPES

AUTO_FRACTION = 100
"""``dt: auto`` is the shortest pair-type contact time divided by this."""
WARN_FRACTION = 20
"""A given dt above (shortest contact time) / WARN_FRACTION draws a warning."""


def shortest_contact_time(config):
    """(t_c in s, pair type) of the stiffest pair type at its reference velocity."""
    times = []
    for pair in PAIR_TYPES:
        contact = config.contacts[pair]
        velocity = contact.reference_velocity or config.driver.peak_velocity or 1.0
        times.append((contact.law.contact_time(config.effective_mass(pair), velocity), pair))
    return min(times)


def resolve_time_step(config):
    """The run's dt in s: t_c/100 for ``auto``, else the given value (warned if > t_c/20)."""
    t_c, pair = shortest_contact_time(config)
    if config.run.dt == "auto":
        return t_c / AUTO_FRACTION
    if config.run.dt > t_c / WARN_FRACTION:
        warnings.warn(f"run.dt = {config.run.dt:g} s exceeds 1/{WARN_FRACTION} of the {pair} contact time "
                      f"({t_c:.3g} s); results may be inaccurate (dt: auto gives {t_c / AUTO_FRACTION:.3g} s)",
                      stacklevel=2)
    return float(config.run.dt)


def step_end_times(first_step, count, dt):
    """The times (s) at the end of ``count`` steps from step ``first_step``: (k + 1) dt, computed
    as k dt + dt, the way the integrators form t + dt (so both backends see the same base motion)."""
    return (first_step + np.arange(count)) * dt + dt

"""Fig. 5: grain and base heights over a few base periods of one run (``granflow plot trajectories``).

The bottom z − r of every grain of one replica (``replica``: a run of ``run.replicas: R`` holds R
independent beds; default the first) and the base z_b, with the start of each grain–base
interaction of that replica marked by its type and the contacts of the extended type II ones
traced in red, when the run had the ``collision_typing`` diagnostic (without it, grains and base
only, with a warning). Heights in mm, times in ms.
"""
import math
import warnings

import numpy as np
import yaml

from granflow.analysis.plots import open_kind, output_path, plt, save_figure
from granflow.analysis.single_particle_plots import TYPE_COLOURS, TYPE_LABELS
from granflow.config.fields import build_component
from granflow.diagnostics.collision_types import COLLISION_TYPES
from granflow.errors import InputError
from granflow.io.netcdf_reader import read_dataset
from granflow.io.result_files import RUN

EXTENDED_CODE = COLLISION_TYPES.index("extended_II") + 1
"""interaction_type code of an extended type II interaction."""

INTERACTIONS = ("interaction_grain", "interaction_start", "interaction_contact_time", "interaction_type")
"""The collision_typing results the figure marks (``interaction_grain`` counts within a replica)."""


def plot_trajectories(run, path, cycles=3.0, start=None, replica=0):
    """Fig. 5 from the run file ``run``: replica ``replica``'s grains and the base over
    ``cycles`` base periods from ``start`` (s; default: the first frame), extended type II
    interactions in red."""
    path = output_path(path)
    result = open_kind(run, RUN)
    period = _base_period(result)
    typed = "collision_typing" in result.diagnostics
    if not typed:
        warnings.warn(f"{run}: the run had no collision_typing diagnostic, so its interactions are not marked "
                      "(add {type: collision_typing} to its diagnostics to mark them)")
    _, variables = read_dataset(run, ("time", "position", "grain_radius", "base_position", "grain_replica",
                                      "interaction_replica", *(INTERACTIONS if typed else ())))
    if "position" not in variables:
        raise InputError(f"{run}: no variable position (the run left it out: output.fields); the trajectories "
                         "need it")
    replicas = int(np.max(variables["grain_replica"].value)) + 1 if "grain_replica" in variables else 1
    if not 0 <= replica < replicas:
        raise InputError(f"--replica: {run} holds replicas 0 to {replicas - 1}, not {replica}")
    own = (variables["grain_replica"].value == replica) if replicas > 1 else slice(None)
    time = variables["time"].value
    first = time[0] if start is None else start
    window = (time >= first) & (time <= first + cycles * period)
    if window.sum() < 2:
        raise InputError(f"{run}: fewer than two frames between {first:g} s and {first + cycles * period:g} s")
    t, base = time[window], variables["base_position"].value[window]
    bottom = variables["position"].value[window][:, own, 2] - variables["grain_radius"].value[own]
    figure, axis = plt.subplots(figsize=(11.0, 5.0))
    axis.plot(t * 1e3, bottom * 1e3, color="tab:grey", lw=0.6, alpha=0.7)
    axis.plot(t * 1e3, base * 1e3, color="black", lw=2.0, label="base z$_b$")
    if typed:
        present = ~np.ma.getmaskarray(variables["interaction_start"].value)  # an empty table is one masked entry
        if "interaction_replica" in variables:
            present &= np.ma.getdata(variables["interaction_replica"].value) == replica
        _mark_interactions(axis, {name: np.ma.getdata(variables[name].value)[present] for name in INTERACTIONS},
                           t, base, bottom)
    axis.plot([], [], color="tab:grey", lw=0.6, label="grain bottom z - r")
    of = f", replica {replica} of {replicas}" if replicas > 1 else ""
    axis.set(xlabel="time t (ms)", ylabel="height (mm)",
             title=f"{1.0 / period:g} Hz: {bottom.shape[1]} grains over {cycles:g} base periods{of}")
    axis.legend(fontsize=8, loc="upper right")
    axis.grid(alpha=0.3)
    return save_figure(figure, path)


def _mark_interactions(axis, interactions, t, base, bottom):
    """Mark the start of each interaction of the table ``interactions`` (INTERACTIONS -> arrays)
    within the times ``t`` (s) on the base heights ``base``, and trace the grain bottoms
    ``bottom`` (m) of the extended type II ones in red."""
    starts = interactions["interaction_start"]
    shown = (starts >= t[0]) & (starts <= t[-1])
    for code, (colour, label) in enumerate(zip(TYPE_COLOURS, TYPE_LABELS), start=1):
        chosen = shown & (interactions["interaction_type"] == code)
        axis.scatter(starts[chosen] * 1e3, np.interp(starts[chosen], t, base) * 1e3, s=14, color=colour,
                     zorder=4, label=f"{label} start ({chosen.sum()})")
    for k in np.flatnonzero(shown & (interactions["interaction_type"] == EXTENDED_CODE)):
        begin, end = starts[k], starts[k] + interactions["interaction_contact_time"][k]
        inside = (t >= begin) & (t <= end)
        segment = np.concatenate(([begin], t[inside], [end]))
        axis.plot(segment * 1e3, np.interp(segment, t, bottom[:, int(interactions["interaction_grain"][k])]) * 1e3,
                  color=TYPE_COLOURS[EXTENDED_CODE - 1], lw=2.5, zorder=3)
    axis.plot([], [], color=TYPE_COLOURS[EXTENDED_CODE - 1], lw=2.5, label="extended type II contact")


def _base_period(result):
    """The base period (s) of the driver of the run file ``result``; an InputError if none."""
    config = yaml.safe_load(result.attributes.get("config", "")) or {}
    try:
        driver = build_component("driver", config.get("driver"), "driver")
    except InputError as exc:
        raise InputError(f"{result.path}: cannot rebuild the run's driver: {exc}") from None
    if not (math.isfinite(driver.period) and driver.period > 0):
        raise InputError(f"{result.path}: the {driver.name} base of this run has no period to show cycles of")
    return driver.period

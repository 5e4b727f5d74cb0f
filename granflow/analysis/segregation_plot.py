"""The segregation figure (``granflow plot segregation RUN.nc``): each species' centre-of-mass
height against time and the segregation index, from a run with the ``segregation`` diagnostic.

Top: the height of each species (mm above the base's mean position) per output interval, the
intruder's level (dashed) and its rise time (dotted) when the run named an intruder; the mean
over replicas, each replica faint behind it. Bottom: the segregation index S = 2 (h_b − h_a) /
(h_a + h_b) (``granflow.diagnostics.segregation``). Times in s.
"""
import math

import numpy as np

from granflow.analysis.plots import open_kind, output_path, plt, save_figure
from granflow.errors import InputError
from granflow.io.netcdf_reader import read_dataset
from granflow.io.result_files import RUN

NEEDED = ("segregation_time", "species_height", "segregation_index")
"""The segregation results the figure draws."""
OPTIONAL = ("species_height_per_replica", "intruder_level", "intruder_rise_time")


def plot_segregation(run, path):
    """Draw the segregation figure of the run file ``run`` into ``path``; returns the figure's
    path. An InputError if ``run`` is not a run output or lacks the segregation results."""
    path = output_path(path)
    open_kind(run, RUN)
    _, variables = read_dataset(run, (*NEEDED, *OPTIONAL))
    for name in NEEDED:
        if name not in variables:
            raise InputError(f"{run}: no {name} (a result of the segregation diagnostic: add {{type: segregation}} "
                             "to the run config's diagnostics and run it again)")
    time = np.ma.filled(np.ma.asarray(variables["segregation_time"].value, dtype=float), math.nan)
    if np.isfinite(time).sum() < 2:
        raise InputError(f"{run}: fewer than two output intervals of segregation results")
    heights = variables["species_height"]
    names = (str(heights.attributes.get("species", "")).split()
             or [f"species {k}" for k in range(heights.value.shape[1])])
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8.0, 7.0), sharex=True, height_ratios=(2.0, 1.0))
    _draw_heights(top, time, np.ma.filled(heights.value, math.nan), names, variables.get("species_height_per_replica"))
    if "intruder_level" in variables:
        top.plot(time, np.ma.filled(variables["intruder_level"].value, math.nan) * 1e3, color="black", ls="--", lw=1.0,
                 label="intruder level")
    rise = float(np.ma.filled(variables["intruder_rise_time"].value, math.nan)) if "intruder_rise_time" in variables \
        else math.nan
    if math.isfinite(rise):
        top.axvline(time[0] - (time[1] - time[0]) + rise, color="black", ls=":", lw=1.0,
                    label=f"intruder rise time {rise:.3g} s")
    top.set(ylabel="centre-of-mass height (mm)", title=f"{run}: species heights above the base's mean position")
    top.legend(fontsize=8, loc="best")
    top.grid(alpha=0.3)
    bottom.plot(time, np.ma.filled(variables["segregation_index"].value, math.nan), color="tab:purple")
    bottom.axhline(0.0, color="black", lw=0.6)
    bottom.set(xlabel="time t (s)", ylabel="segregation index S")
    bottom.set_title(variables["segregation_index"].long_name, fontsize=9)
    bottom.grid(alpha=0.3)
    return save_figure(figure, path)


def _draw_heights(axis, time, heights, names, per_replica):
    """Each species' height (m, (intervals, species)) in mm, with each replica's faint behind."""
    for k, name in enumerate(names):
        line, = axis.plot(time, heights[:, k] * 1e3, lw=1.8, label=name)
        if per_replica is not None:
            for series in np.ma.filled(per_replica.value, math.nan)[:, :, k]:
                axis.plot(time, series * 1e3, color=line.get_color(), lw=0.6, alpha=0.3)

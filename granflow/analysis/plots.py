"""Figures of the vibrated-bed study, drawn from granflow's netCDF files (matplotlib, Agg).

- ``plot_flux``: Fig. 1 — mean heat flux ± standard error against base frequency (log axis)
  from one or more sweep summaries (``granflow sweep``), one curve per summary, variant and set
  of other swept values (replicas averaged), and the same normalised by its plateau, the mean
  over ``PLATEAU`` (the paper: flat there, ~30% lower at 15 Hz, ~0 at 20 kHz).
- ``plot_trajectories``: Fig. 5 — the bottom z − r of every grain and the base z_b over a few
  base periods of one run, extended type II interactions (collision_typing) highlighted.
- ``plot_contact_laws``: heat flux, granular temperature profile (the ``profiles`` diagnostic)
  and collision-type fractions side by side, one entry per variant of a sweep summary.

Heights in mm, times in ms, frequencies in Hz, fluxes in W m⁻².
"""
import math
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import netCDF4  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from granflow.analysis.single_particle_plots import DPI, TYPE_COLOURS, TYPE_LABELS  # noqa: E402
from granflow.diagnostics.collision_types import COLLISION_TYPES  # noqa: E402
from granflow.errors import InputError  # noqa: E402

PLATEAU = (50.0, 5000.0)
"""Frequency band (Hz) whose mean flux is the plateau the flux is normalised by."""

EXTENDED_CODE = COLLISION_TYPES.index("extended_II") + 1
"""interaction_type code of an extended type II interaction."""


def read_summary(path):
    """The done rows of a sweep summary as a dict of arrays, plus ``parameters`` (swept keys)."""
    try:
        with netCDF4.Dataset(path) as ds:
            ds.set_auto_mask(False)
            table = {name: np.asarray(variable[:]) for name, variable in ds.variables.items()}
            parameters = ds.getncattr("parameters").split()
    except (OSError, AttributeError) as exc:
        raise InputError(f"{path}: not a sweep summary ({exc})") from None
    done = table["status"] == "done"
    return {name: values[done] for name, values in table.items()}, parameters


def plateau_flux(frequency, flux):
    """Mean of ``flux`` over the points with frequency in ``PLATEAU`` (NaN if none)."""
    inside = (frequency >= PLATEAU[0]) & (frequency <= PLATEAU[1])
    return float(np.mean(flux[inside])) if inside.any() else math.nan


def _groups(table, keys):
    """{label: row indices} of the rows sharing the values of ``keys`` (and the grain radius)."""
    groups = {}
    for row in range(len(table["point"])):
        parts = [f"r = {table['grain_radius'][row] * 1e3:.3g} mm"]
        parts += [str(table["variant"][row])] if "variant" in table else []
        parts += [f"{key} = {table[key][row]}" for key in keys]
        groups.setdefault(", ".join(parts), []).append(row)
    return groups


def _replica_mean(values, errors):
    """Mean of replicas and its standard error, sqrt(Σ se²) / n."""
    return float(np.mean(values)), float(np.sqrt(np.sum(np.square(errors))) / len(errors))


def plot_flux(summaries, path):
    """Fig. 1 from the summary files ``summaries``: q(f) with error bars, and q / plateau."""
    figure, (left, right) = plt.subplots(1, 2, figsize=(12.0, 4.8))
    for summary in summaries:
        table, parameters = read_summary(summary)
        others = [key for key in parameters if key != "driver.frequency"]
        for label, rows in _groups(table, others).items():
            frequency, values, errors = (table[name][rows] for name in ("frequency", "mean_heat_flux",
                                                                         "mean_heat_flux_stderr"))
            frequencies = np.unique(frequency)
            flux, stderr = np.array([_replica_mean(values[frequency == f], errors[frequency == f])
                                     for f in frequencies]).T
            left.errorbar(frequencies, flux, stderr, marker="o", ms=4, capsize=3, label=label)
            plateau = plateau_flux(frequencies, flux)
            right.errorbar(frequencies, flux / plateau, stderr / plateau, marker="o", ms=4, capsize=3,
                           label=f"{label} (plateau {plateau:.3g} W m-2)")
    for axis in (left, right):
        axis.axvspan(*PLATEAU, color="grey", alpha=0.08, lw=0)
        axis.set(xscale="log", xlabel="base frequency f (Hz)")
        axis.grid(alpha=0.3, which="both")
        axis.legend(fontsize=8)
    left.set(ylabel="mean heat flux q (W m$^{-2}$)", title="heat flux at fixed RMS base velocity")
    right.axhline(1.0, color="black", lw=0.6)
    right.set(ylabel=f"q / mean q over {PLATEAU[0]:g} Hz - {PLATEAU[1]:g} Hz", title="normalised by the plateau")
    return _save(figure, path)


def plot_trajectories(run, path, cycles=3.0, start=None):
    """Fig. 5 from the run file ``run``: grains and base over ``cycles`` base periods from
    ``start`` (s; default: the first frame), extended type II interactions in red."""
    with netCDF4.Dataset(run) as ds:
        ds.set_auto_mask(False)
        frequency = yaml.safe_load(ds.getncattr("config"))["driver"]["frequency"]
        time = ds["time"][:]
        bottom = ds["position"][:, :, 2] - ds["grain_radius"][:]
        base = ds["base_position"][:]
        interactions = {name: ds[name][:] for name in ("interaction_grain", "interaction_start",
                                                         "interaction_contact_time", "interaction_type")}
    first = time[0] if start is None else start
    window = (time >= first) & (time <= first + cycles / frequency)
    if window.sum() < 2:
        raise InputError(f"{run}: fewer than two frames between {first:g} s and {first + cycles / frequency:g} s")
    t, bottom, base = time[window], bottom[window], base[window]
    figure, axis = plt.subplots(figsize=(11.0, 5.0))
    axis.plot(t * 1e3, bottom * 1e3, color="tab:grey", lw=0.6, alpha=0.7)
    axis.plot(t * 1e3, base * 1e3, color="black", lw=2.0, label="base z$_b$")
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
    axis.plot([], [], color="tab:grey", lw=0.6, label="grain bottom z - r")
    axis.set(xlabel="time t (ms)", ylabel="height (mm)",
             title=f"{frequency:g} Hz: {bottom.shape[1]} grains over {cycles:g} base periods")
    axis.legend(fontsize=8, loc="upper right")
    axis.grid(alpha=0.3)
    return _save(figure, path)


def plot_contact_laws(summary, path):
    """Flux, granular temperature T(z) and collision-type fractions per variant of the sweep
    summary ``summary`` (the profiles are read from the points' run files next to it)."""
    table, _ = read_summary(summary)
    if "variant" not in table:
        raise InputError(f"{summary}: the sweep has no variants to compare")
    variants = list(dict.fromkeys(table["variant"]))
    figure, (flux_axis, profile_axis, type_axis) = plt.subplots(1, 3, figsize=(15.0, 4.8))
    positions = np.arange(len(variants))
    bottoms = np.zeros(len(variants))
    for k, variant in enumerate(variants):
        rows = np.flatnonzero(table["variant"] == variant)
        flux, stderr = _replica_mean(table["mean_heat_flux"][rows], table["mean_heat_flux_stderr"][rows])
        flux_axis.bar(k, flux, yerr=stderr, capsize=4, color=f"C{k}")
        height, temperature = _mean_profile([Path(summary).parent / f"{table['name'][row]}.nc" for row in rows])
        profile_axis.plot(temperature, height * 1e3, marker=".", color=f"C{k}", label=variant)
    for code, (kind, colour, label) in enumerate(zip(COLLISION_TYPES, TYPE_COLOURS, TYPE_LABELS), start=1):
        fractions = np.array([np.mean(table[f"fraction_type_{kind}"][table["variant"] == v]) for v in variants])
        type_axis.bar(positions, fractions, bottom=bottoms, color=colour, label=label)
        bottoms += fractions
    for axis in (flux_axis, type_axis):
        axis.set_xticks(positions, variants)
    flux_axis.set(ylabel="mean heat flux q (W m$^{-2}$)", title="heat flux ± standard error")
    profile_axis.set(xlabel="granular temperature T (m$^2$ s$^{-2}$)", ylabel="height above the base (mm)",
                     xscale="log", title="granular temperature profile")
    type_axis.set(ylabel="fraction of grain-base interactions", ylim=(0, 1.2), title="collision types")
    profile_axis.legend(fontsize=8)
    type_axis.legend(fontsize=8, loc="upper center", ncol=3)
    for axis in (flux_axis, profile_axis, type_axis):
        axis.grid(alpha=0.3)
    return _save(figure, path)


def _mean_profile(paths):
    """(bin heights in m, granular temperature in m² s⁻² averaged over the runs ``paths``)."""
    heights, temperatures = [], []
    for path in paths:
        with netCDF4.Dataset(path) as ds:
            if "granular_temperature" not in ds.variables:
                raise InputError(f"{path}: no granular_temperature (the run needs the profiles diagnostic)")
            ds.set_auto_mask(False)
            heights.append(ds["profile_height"][:])
            temperatures.append(ds["granular_temperature"][:])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # bins empty in every run stay NaN
        return heights[0], np.nanmean(temperatures, axis=0)


def _save(figure, path):
    figure.tight_layout()
    figure.savefig(path, dpi=DPI)
    plt.close(figure)
    return Path(path)

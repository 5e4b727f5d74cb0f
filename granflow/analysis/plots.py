"""Figures of the vibrated-bed study, drawn from granflow's netCDF files (matplotlib, Agg).

- ``plot_flux``: Fig. 1 — mean heat flux ± standard error against base frequency (log axis)
  from one or more sweep summaries (``granflow sweep``), one curve per summary, variant and set
  of other swept values (replicas averaged), and the same normalised by its plateau, the mean
  over ``PLATEAU`` (the paper: flat there, ~30% lower at 15 Hz, ~0 at 20 kHz).
- ``plot_trajectories`` (``granflow.analysis.trajectories_plot``): Fig. 5 — one replica's
  grains and the base over a few base periods of one run.
- ``plot_contact_laws``: heat flux, granular temperature profile (the ``profiles`` diagnostic)
  and collision-type fractions side by side, one entry per variant of a sweep summary.
- ``plot_contact_models``: heat flux, and the dissipation rate per base area split by pair type
  and mechanism (normal damping, tangential friction, rolling resistance), one entry per variant
  of a sweep summary (``configs/contact_model_comparison.yaml``).
- ``plot_single_particle``: the figures of ``granflow.analysis.single_particle_plots`` from the
  file of ``granflow single-particle``, into a folder.

Each checks that its input is the kind of result it draws (``granflow.io.result_files``) and has
the results it needs, and says in one line (InputError) what a file is, or lacks and which
diagnostic gives it. A figure goes to ``output_path(-o)``. Heights in mm, times in ms,
frequencies in Hz, fluxes in W m⁻².
"""
import math
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import numpy as np  # noqa: E402
import yaml  # noqa: E402
from matplotlib.backend_bases import FigureCanvasBase  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from granflow.analysis import single_particle_plots  # noqa: E402
from granflow.analysis.single_particle_plots import DPI, TYPE_COLOURS, TYPE_LABELS  # noqa: E402
from granflow.analysis.sweep_summary import SWEPT_KEY, column_source  # noqa: E402
from granflow.diagnostics.collision_types import COLLISION_TYPES  # noqa: E402
from granflow.diagnostics.collisions import FRACTIONS  # noqa: E402
from granflow.errors import InputError  # noqa: E402
from granflow.io.netcdf_reader import read_dataset  # noqa: E402
from granflow.io.result_files import RUN, SINGLE_PARTICLE, SWEEP_SUMMARY, open_result  # noqa: E402
from granflow.kernels.numpy_friction import MECHANISMS  # noqa: E402

PLATEAU = (50.0, 5000.0)
"""Frequency band (Hz) whose mean flux is the plateau the flux is normalised by."""

FIGURES = {RUN: "granflow plot trajectories", SWEEP_SUMMARY: "granflow plot flux, contact-laws or contact-models",
           SINGLE_PARTICLE: "granflow plot single-particle"}
"""The command that draws each kind of result file."""


def output_path(path):
    """The file a figure given ``-o path`` is written to: ``path``, with ``.png`` added if it has
    no extension. An InputError if its folder does not exist, it is a folder, or matplotlib
    does not know its format."""
    path = Path(path)
    if not path.suffix:
        path = path.with_suffix(".png")
    formats = FigureCanvasBase.get_supported_filetypes()
    if path.suffix[1:].lower() not in formats:
        raise InputError(f"{path}: unknown figure format {path.suffix!r} (known: {', '.join(sorted(formats))})")
    if not path.parent.is_dir():
        raise InputError(f"{path}: no such folder {path.parent}")
    if path.is_dir():
        raise InputError(f"{path}: is a folder, not a figure file")
    return path


def open_kind(path, kind):
    """The ResultFile of ``path``; an InputError unless it is a ``kind`` file."""
    result = open_result(path)
    if result.kind is None:
        raise InputError(f"{path}: not a {kind} (nor any other granflow result file)")
    if result.kind != kind:
        raise InputError(f"{path}: a {result.kind}, not a {kind} (draw it with {FIGURES[result.kind]})")
    return result


def require_columns(table, names, path):
    """An InputError naming the first of ``names`` missing from the summary ``table`` and the
    diagnostic that gives it."""
    for name in names:
        if name not in table:
            source = column_source(name)
            how = (f" (a result of the {source} diagnostic: add {{type: {source}}} to the run config's diagnostics "
                   "and run the sweep again)") if source else ""
            raise InputError(f"{path}: no {name}{how}")


def read_summary(path):
    """The done rows of a sweep summary as a dict of arrays, plus ``parameters`` (swept keys)."""
    result = open_kind(path, SWEEP_SUMMARY)
    table = {variable.attributes.get(SWEPT_KEY, name): variable.value for name, variable in read_dataset(path)[1].items()}
    done = np.asarray(table["status"]) == "done"
    return {name: values[done] for name, values in table.items()}, result.attributes.get("parameters", "").split()


def plateau_flux(frequency, flux):
    """Mean of ``flux`` over the points with frequency in ``PLATEAU`` (NaN if none)."""
    inside = (frequency >= PLATEAU[0]) & (frequency <= PLATEAU[1])
    return float(np.mean(flux[inside])) if inside.any() else math.nan


def groups_of(table, keys):
    """{label: row indices} of the rows sharing the values of ``keys`` (and the grain radius)."""
    groups = {}
    for row in range(len(table["point"])):
        parts = [f"r = {table['grain_radius'][row] * 1e3:.3g} mm"]
        parts += [str(table["variant"][row])] if "variant" in table else []
        parts += [f"{key} = {table[key][row]}" for key in keys]
        groups.setdefault(", ".join(parts), []).append(row)
    return groups


def replica_mean(values, errors):
    """Mean of replicas and its standard error, sqrt(Σ se²) / n."""
    return float(np.mean(values)), float(np.sqrt(np.sum(np.square(errors))) / len(errors))


def plot_flux(summaries, path):
    """Fig. 1 from the summary files ``summaries``: q(f) with error bars, and q / plateau."""
    path = output_path(path)
    figure, (left, right) = plt.subplots(1, 2, figsize=(12.0, 4.8))
    for summary in summaries:
        table, parameters = read_summary(summary)
        require_columns(table, ("mean_heat_flux", "mean_heat_flux_stderr"), summary)
        others = [key for key in parameters if key != "driver.frequency"]
        for label, rows in groups_of(table, others).items():
            frequency, values, errors = (table[name][rows] for name in ("frequency", "mean_heat_flux",
                                                                         "mean_heat_flux_stderr"))
            frequencies = np.unique(frequency)
            flux, stderr = np.array([replica_mean(values[frequency == f], errors[frequency == f])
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
    return save_figure(figure, path)


def plot_contact_laws(summary, path):
    """Flux, granular temperature T(z) and collision-type fractions per variant of the sweep
    summary ``summary`` (the profiles are read from the points' run files next to it)."""
    path = output_path(path)
    table, _ = read_summary(summary)
    if "variant" not in table:
        raise InputError(f"{summary}: the sweep has no variants to compare")
    require_columns(table, ("mean_heat_flux", "mean_heat_flux_stderr", *(column.name for column in FRACTIONS.values())),
             summary)
    variants = list(dict.fromkeys(table["variant"]))
    figure, (flux_axis, profile_axis, type_axis) = plt.subplots(1, 3, figsize=(15.0, 4.8))
    positions = np.arange(len(variants))
    bottoms = np.zeros(len(variants))
    for k, variant in enumerate(variants):
        rows = np.flatnonzero(table["variant"] == variant)
        flux, stderr = replica_mean(table["mean_heat_flux"][rows], table["mean_heat_flux_stderr"][rows])
        flux_axis.bar(k, flux, yerr=stderr, capsize=4, color=f"C{k}")
        height, temperature = _mean_profile([Path(summary).with_name(f"{table['name'][row]}{Path(summary).suffix}")
                                             for row in rows])
        profile_axis.plot(temperature, height * 1e3, marker=".", color=f"C{k}", label=variant)
    for code, (kind, colour, label) in enumerate(zip(COLLISION_TYPES, TYPE_COLOURS, TYPE_LABELS), start=1):
        fractions = np.array([np.mean(table[FRACTIONS[kind].name][table["variant"] == v]) for v in variants])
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
    return save_figure(figure, path)


def _mean_profile(paths):
    """(bin heights in m, granular temperature in m² s⁻² averaged over the runs ``paths``)."""
    heights, temperatures = [], []
    for path in paths:
        _, variables = read_dataset(path, ("profile_height", "granular_temperature"))
        if "granular_temperature" not in variables:
            raise InputError(f"{path}: no granular_temperature (the run needs the profiles diagnostic)")
        heights.append(np.ma.getdata(variables["profile_height"].value))
        temperatures.append(np.ma.filled(variables["granular_temperature"].value.astype(float), np.nan))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # bins empty in every run stay NaN
        return heights[0], np.nanmean(temperatures, axis=0)


PAIR_LABELS = {"grain_grain": "g–g", "grain_wall": "g–w", "grain_base": "g–b"}  # under the dissipation bars
MECHANISM_LABELS = {"normal": "normal damping", "tangential": "tangential friction (damping + sliding)",
                    "rolling": "rolling resistance (damping + slipping)"}
MECHANISM_COLOURS = {"normal": "tab:blue", "tangential": "tab:orange", "rolling": "tab:green"}


def dissipation_name(pair, mechanism):
    """The run summary's energy (J) dissipated by ``mechanism`` in a pair type's contacts over the
    measurement (``granflow.energy_balance.dissipation_variables``)."""
    return f"dissipated_energy_{pair}_{mechanism}"


def plot_contact_models(summary, path):
    """Per variant of the sweep summary ``summary``: heat flux ± standard error; dissipation rate
    per base area (W m⁻², the flux's units) per pair type stacked by mechanism, from the summary's
    columns or the points' run files next to it (``_dissipation_rates``; a mechanism a variant
    lacks is left out, a variant without any split marked); each mechanism's share."""
    path = output_path(path)
    table, _ = read_summary(summary)
    if "variant" not in table:
        raise InputError(f"{summary}: the sweep has no variants to compare")
    require_columns(table, ("mean_heat_flux", "mean_heat_flux_stderr"), summary)
    variants = list(dict.fromkeys(table["variant"]))
    rates, fluxes = {}, {}
    for variant in variants:
        rows = np.flatnonzero(table["variant"] == variant)
        fluxes[variant] = replica_mean(table["mean_heat_flux"][rows], table["mean_heat_flux_stderr"][rows])
        found = [_dissipation_rates(summary, table, row) for row in rows]
        rates[variant] = {key: float(np.mean([f[key] for f in found if key in f])) for f in found for key in f}
    if not any(rates.values()):
        raise InputError(f"{summary}: no {dissipation_name('grain_grain', 'normal')} (nor any dissipated_energy_"
                         "<pair type>_<mechanism>) in the summary or its points' run files: they were run by a "
                         "granflow without the dissipation split; run the sweep again")
    figure, axes = plt.subplots(1, 3, figsize=(17.0, 5.2), gridspec_kw={"width_ratios": (1.0, 2.2, 1.0)})
    positions = np.arange(len(variants))
    for k, (flux, stderr) in enumerate(fluxes.values()):
        axes[0].bar(k, flux, yerr=stderr, capsize=4, color=f"C{k}")
        axes[0].annotate(f"{flux:.3g} ± {stderr:.2g}", (k, flux + stderr), xytext=(0, 2), textcoords="offset points",
                         ha="center", va="bottom", fontsize=7)
    axes[0].set(ylabel="mean heat flux q (W m$^{-2}$)", title="heat flux ± standard error",
                ylim=(0, 1.2 * axes[0].get_ylim()[1]))
    _draw_split(axes[1], variants, rates, fluxes)
    bottoms = np.zeros(len(variants))
    for mechanism in MECHANISMS:
        shares = np.array([sum(v for (_, m), v in rates[variant].items() if m == mechanism)
                           / max(sum(rates[variant].values()), np.finfo(float).tiny) for variant in variants])
        axes[2].bar(positions, shares, bottom=bottoms, color=MECHANISM_COLOURS[mechanism], label=mechanism)
        for x, share, bottom in zip(positions, shares, bottoms):
            if share >= 0.04:
                axes[2].text(x, bottom + share / 2, f"{share:.0%}", ha="center", va="center", fontsize=7)
        bottoms += shares
    for x in np.flatnonzero([not rates[variant] for variant in variants]):
        axes[2].text(x, 0.5, "no dissipation\nsplit", ha="center", va="center", fontsize=7)
    axes[2].set(ylabel="share of the dissipation", ylim=(0, 1.15), title="dissipation by mechanism")
    axes[2].legend(fontsize=8, loc="upper center", ncol=3)
    for axis in axes:
        axis.grid(alpha=0.3, axis="y")
        if axis is not axes[1]:
            axis.set_xticks(positions, variants, rotation=30, ha="right")
    return save_figure(figure, path)


def _draw_split(axis, variants, rates, fluxes):
    """Per variant, a group of one bar per pair type stacked by mechanism (W m⁻²), with the
    variant's total and its ratio to the injected flux q written above it."""
    width = 0.8 / len(PAIR_LABELS)
    ticks, top = [], 0.0
    for k, variant in enumerate(variants):
        heights = []
        for j, pair in enumerate(PAIR_LABELS):
            ticks.append(k + (j - (len(PAIR_LABELS) - 1) / 2) * width)
            bottom = 0.0
            for mechanism in MECHANISMS:
                if (pair, mechanism) in rates[variant]:
                    value = rates[variant][pair, mechanism]
                    axis.bar(ticks[-1], value, width=0.9 * width, bottom=bottom, color=MECHANISM_COLOURS[mechanism])
                    bottom += value
            heights.append(bottom)
        total, flux = sum(rates[variant].values()), fluxes[variant][0]
        text = (f"Σ {total:.3g} W m$^{{-2}}$\n= " + (f"{total / flux:.2f} q" if flux > 0 else "(q ≤ 0)")
                if rates[variant] else "no dissipation\nsplit")
        axis.annotate(text, (k, max(heights)), xytext=(0, 3), textcoords="offset points", ha="center", va="bottom",
                      fontsize=7)
        axis.annotate(variant, (k, 0), xycoords=("data", "axes fraction"), xytext=(0, -20), textcoords="offset points",
                      ha="center", va="top", fontsize=9)
        top = max(top, *heights)
    axis.set_xticks(ticks, list(PAIR_LABELS.values()) * len(variants), fontsize=7)
    axis.legend(handles=[Patch(color=MECHANISM_COLOURS[m], label=MECHANISM_LABELS[m]) for m in MECHANISMS],
                fontsize=8, loc="upper left")
    axis.set(ylabel="dissipation rate per base area (W m$^{-2}$)", ylim=(0, 1.45 * top if top > 0 else 1.0),
             title="dissipation by pair type (g–g grain–grain, g–w wall, g–b base) and mechanism;\n"
                   "Σ: the variant's total, as a multiple of its heat flux q")


def _dissipation_rates(summary, table, row):
    """{(pair type, mechanism): W m⁻²} of the summary's row ``row``: the energy the summary or the
    point's run file holds over its measurement time and base area (empty without the run file)."""
    run = Path(summary).with_name(f"{table['name'][row]}{Path(summary).suffix}")
    if not run.is_file():
        return {}
    names = [dissipation_name(pair, mechanism) for pair in PAIR_LABELS for mechanism in MECHANISMS]
    attributes, variables = read_dataset(run, ("measurement_time", *names))
    values = {name: float(table[name][row]) if name in table else math.nan for name in ["measurement_time", *names]}
    values.update({name: float(variables[name].value) for name in variables if not np.isfinite(values[name])})
    radius = ((yaml.safe_load(attributes.get("config", "")) or {}).get("cell") or {}).get("radius")
    if not (radius and values["measurement_time"] > 0):
        return {}
    area_time = values["measurement_time"] * math.pi * float(radius) ** 2
    return {(pair, mechanism): values[dissipation_name(pair, mechanism)] / area_time for pair in PAIR_LABELS
            for mechanism in MECHANISMS if np.isfinite(values[dissipation_name(pair, mechanism)])}


def plot_single_particle(path, directory):
    """The single-particle figures of the ``granflow single-particle`` file ``path``, drawn into
    the folder ``directory`` (created if missing); returns the paths of the PNG files."""
    open_kind(path, SINGLE_PARTICLE)
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise InputError(f"{directory}: exists and is not a folder")
    return single_particle_plots.plot_single_particle(path, directory)


def save_figure(figure, path):
    figure.tight_layout()
    figure.savefig(path, dpi=DPI)
    plt.close(figure)
    return Path(path)

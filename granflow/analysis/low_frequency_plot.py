"""The low-frequency study's figure (issue 18): heat flux relative to its value at 100 Hz.

``plot_low_frequency`` draws, from one or more sweep summaries (``granflow sweep``), q(f) /
q(f_ref) against the base frequency (log axis) for each chosen estimator of the
``flux_estimators`` diagnostic (or ``heat_flux``'s ``mean_heat_flux``) and each variant, with
error bars, and beside it the fraction of grain–base interactions that are extended type II (the
``collision_typing`` diagnostic). The band the paper reports at 15 Hz (a loss of 20–40%) is
shaded. ``ratio_rows`` gives the same numbers as a table (``granflow plot low-frequency`` prints
it as Markdown). ``plot_protocol`` and ``protocol_rows`` do the same for the measurement windows
of ``granflow.analysis.protocol_windows`` cut from a protocol sweep's run files, one panel per
window (``granflow plot protocol``).

Errors. A point's error is the estimator's ``_replica_stderr`` (the scatter of its
``run.replicas`` beds over √R) where the summary has it and it is finite, else its single-run
``_stderr``; points of one frequency that differ only in the seed are averaged (error
√Σσ² / n). The ratio's error adds the relative errors of q(f) and q(f_ref) in quadrature, so the
reference point itself is 1 with no bar and its error is in every other bar. Fluxes in W m⁻²,
frequencies in Hz, fractions in %.
"""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend is chosen first)
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from granflow.analysis.plots import (groups_of, output_path, read_summary, replica_mean,  # noqa: E402
                                     require_columns, save_figure)
from granflow.analysis.protocol_windows import summary_windows  # noqa: E402
from granflow.diagnostics.collisions import FRACTIONS  # noqa: E402
from granflow.errors import InputError  # noqa: E402

REFERENCE = 100.0
"""Default reference frequency (Hz): the paper's plateau, inside every hypothesis's sweep."""

DEFAULT_ESTIMATORS = ("gross_heat_flux",)
"""Estimators drawn when none is chosen: the base's gross work, today's heat flux."""

PAPER_LOSS = (0.6, 0.8)
"""q(15 Hz) / q(plateau) the paper reports: a loss of 20-40% (shaded)."""

LINE_STYLES = ("-", "--", ":", "-.", (0, (5, 1, 1, 1, 1, 1)))
"""Line style of each estimator drawn (a variant keeps one colour)."""

EXTENDED = FRACTIONS["extended_II"].name
"""Summary column of the extended type II fraction."""


def estimator_series(summary, estimator, reference=REFERENCE, label_prefix=""):
    """[(label, frequencies, q, σ, ratio, ratio error, extended type II %)] of ``estimator`` in
    the sweep summary ``summary``, one entry per variant (and other swept values), the ratio
    q(f) / q(``reference``) of the same variant. An InputError names a missing column, or a
    variant without a point at the reference frequency."""
    table, parameters = read_summary(summary)
    require_columns(table, (estimator, f"{estimator}_stderr", EXTENDED), summary)
    errors = _errors(table, estimator)
    others = [key for key in parameters if key != "driver.frequency"]
    series = []
    for label, rows in groups_of(table, others).items():
        frequency = table["frequency"][rows]
        values, sigma, extended = table[estimator][rows], errors[rows], table[EXTENDED][rows]
        frequencies = np.unique(frequency)
        q, dq = np.array([replica_mean(values[frequency == f], sigma[frequency == f]) for f in frequencies]).T
        fraction = np.array([100.0 * np.mean(extended[frequency == f]) for f in frequencies])
        ratio, ratio_error = relative_to(frequencies, q, dq, reference, f"{summary}: {label}")
        series.append((f"{label_prefix}{label}", frequencies, q, dq, ratio, ratio_error, fraction))
    return series


def relative_to(frequencies, q, dq, reference, what):
    """(q / q(reference), its error) for fluxes ``q`` ± ``dq`` at ``frequencies``; the reference
    point is 1 with no error. An InputError, naming ``what``, without a point at ``reference``."""
    at = np.flatnonzero(np.isclose(frequencies, reference))
    if not at.size:
        raise InputError(f"{what} has no point at the reference frequency {reference:g} Hz "
                         f"(its frequencies: {', '.join(f'{f:g}' for f in frequencies)}); choose --reference")
    q_ref, dq_ref = q[at[0]], dq[at[0]]
    ratio = q / q_ref
    ratio_error = np.abs(ratio) * np.hypot(dq / q, dq_ref / q_ref)
    ratio_error[at[0]] = 0.0
    return ratio, ratio_error


def _errors(table, estimator):
    """Each row's error of ``estimator``: its replica error where finite, else its single-run one."""
    single = np.asarray(table[f"{estimator}_stderr"], dtype=float)
    replica = np.asarray(table.get(f"{estimator}_replica_stderr", np.full_like(single, np.nan)), dtype=float)
    return np.where(np.isfinite(replica), replica, single)


def _all_series(summaries, estimators, reference):
    """(estimator, series entry) over ``summaries`` (labels prefixed by the sweep's folder when
    there are several) and ``estimators``."""
    several = len(summaries) > 1
    return [(estimator, entry) for summary in summaries for estimator in estimators
            for entry in estimator_series(summary, estimator, reference,
                                          f"{Path(summary).resolve().parent.name}: " if several else "")]


def plot_low_frequency(summaries, path, estimators=DEFAULT_ESTIMATORS, reference=REFERENCE):
    """The study's figure from the summary files ``summaries`` into ``path``: q(f) / q(reference)
    per estimator and variant with error bars, and the extended type II fraction."""
    path = output_path(path)
    figure, (left, right) = plt.subplots(1, 2, figsize=(13.0, 5.0), gridspec_kw={"width_ratios": [3, 2]})
    colours, styles = {}, {}
    for estimator, (label, frequencies, _, _, ratio, ratio_error, fraction) in _all_series(summaries, estimators,
                                                                                           reference):
        fresh = label not in colours  # a variant's colour; an estimator's line style
        colour = colours.setdefault(label, f"C{len(colours) % 10}")
        style = styles.setdefault(estimator, LINE_STYLES[len(styles) % len(LINE_STYLES)])
        name = label if len(estimators) == 1 else f"{label}, {estimator}"
        left.errorbar(frequencies, ratio, ratio_error, color=colour, ls=style, marker="o", ms=3, capsize=2, lw=1.0,
                      label=name)
        if fresh:  # the fraction is the variant's, whatever the estimator
            right.plot(frequencies, fraction, color=colour, marker="o", ms=3.5, lw=1.0, label=label)
    left.axhspan(*PAPER_LOSS, xmax=0.12, color="tab:red", alpha=0.12, lw=0, label="paper at 15 Hz: 20-40% loss")
    left.axhline(1.0, color="black", lw=0.6)
    left.set(ylabel=f"q(f) / q({reference:g} Hz)", title=f"heat flux relative to {reference:g} Hz")
    right.set(ylabel="extended type II interactions (%)", title="extended type II grain-base interactions")
    for axis in (left, right):
        axis.set(xscale="log", xlabel="base frequency f (Hz)")
        axis.grid(alpha=0.3, which="both")
        axis.legend(fontsize=7)
    return save_figure(figure, path)


def ratio_rows(summaries, estimators=DEFAULT_ESTIMATORS, reference=REFERENCE):
    """(header, rows) of a table of the figure's numbers: per variant and estimator, q(reference)
    ± σ in W m⁻², q(f) / q(reference) ± error at each frequency, and the extended type II % at
    the lowest frequency."""
    entries = _all_series(summaries, estimators, reference)
    frequencies = sorted({float(f) for _, entry in entries for f in entry[1]})
    header = ["series", f"q({reference:g} Hz) W/m²", *(f"{f:g} Hz" for f in frequencies),
              f"ext. II at {frequencies[0]:g} Hz (%)"]
    rows = []
    for estimator, (label, freqs, q, dq, ratio, ratio_error, fraction) in entries:
        at = {float(f): k for k, f in enumerate(freqs)}
        ref = at[min(at, key=lambda f: abs(f - reference))]
        cells = [f"{ratio[at[f]]:.3f} ± {ratio_error[at[f]]:.3f}" if f in at else "" for f in frequencies]
        rows.append([f"{label}, {estimator}", f"{q[ref]:.3f} ± {dq[ref]:.3f}", *cells,
                     f"{fraction[0]:.1f}" if float(freqs[0]) == frequencies[0] else ""])
    return header, rows


def markdown_table(header, rows):
    """The table ``header``, ``rows`` as Markdown lines."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def protocol_series(summary, estimator="gross_heat_flux", reference=REFERENCE):
    """{window label: [(variant label, frequencies, ratio, ratio error)]} of the protocol sweep
    ``summary``: each window of ``protocol_windows`` cut from every point's run file, relative
    to the same window at ``reference`` (a window a point cannot cut leaves its frequency out)."""
    table, parameters = read_summary(summary)
    windows = summary_windows(summary, table, estimator)
    others = [key for key in parameters if key != "driver.frequency"]
    labels = list(dict.fromkeys(label for found in windows.values() for label in found))
    series = {label: [] for label in labels}
    for variant, rows in groups_of(table, others).items():
        for label in labels:
            kept = [row for row in rows if label in windows[row]]
            if not kept:
                continue
            frequency = table["frequency"][kept]
            values, errors = (np.array([windows[row][label][k] for row in kept]) for k in (0, 1))
            frequencies = np.unique(frequency)
            q, dq = np.array([replica_mean(values[frequency == f], errors[frequency == f]) for f in frequencies]).T
            if np.isclose(frequencies, reference).any():
                series[label].append((variant, frequencies,
                                      *relative_to(frequencies, q, dq, reference, f"{summary}: {variant}, {label}")))
    return series


def plot_protocol(summary, path, estimator="gross_heat_flux", reference=REFERENCE):
    """The protocol figure from the sweep ``summary`` into ``path``: one panel per window, the
    variants' q(f) / q(reference) with error bars."""
    path = output_path(path)
    series = protocol_series(summary, estimator, reference)
    columns = min(4, len(series))
    rows = -(-len(series) // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.6 * rows), squeeze=False, sharey=True)
    for axis, (label, entries) in zip(axes.flat, series.items()):
        for variant, frequencies, ratio, ratio_error in entries:
            axis.errorbar(frequencies, ratio, ratio_error, marker="o", ms=3, capsize=2, lw=0.9, label=variant)
        axis.axhspan(*PAPER_LOSS, xmax=0.12, color="tab:red", alpha=0.12, lw=0)
        axis.axhline(1.0, color="black", lw=0.6)
        axis.set(xscale="log", xlabel="base frequency f (Hz)", title=label)
        shown = sorted({float(f) for _, frequencies, _, _ in entries for f in frequencies})
        axis.set_xticks(shown, [f"{f:g}" for f in shown], fontsize=7)  # the sweep's frequencies, not log decades
        axis.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        axis.grid(alpha=0.3, which="both")
    for axis in axes[:, 0]:
        axis.set(ylabel=f"{estimator}(f) / ({reference:g} Hz)")
    for axis in list(axes.flat)[len(series):]:
        axis.set_visible(False)
    axes.flat[0].legend(fontsize=6)
    return save_figure(figure, path)


def protocol_rows(summary, estimator="gross_heat_flux", reference=REFERENCE):
    """(header, rows) of the protocol figure's numbers: per window and variant, the ratio at
    each frequency."""
    series = protocol_series(summary, estimator, reference)
    frequencies = sorted({float(f) for entries in series.values() for entry in entries for f in entry[1]})
    header = ["window", "variant", *(f"{f:g} Hz" for f in frequencies)]
    rows = []
    for label, entries in series.items():
        for variant, freqs, ratio, ratio_error in entries:
            at = {float(f): k for k, f in enumerate(freqs)}
            rows.append([label, variant, *(f"{ratio[at[f]]:.3f} ± {ratio_error[at[f]]:.3f}" if f in at else ""
                                           for f in frequencies)])
    return header, rows

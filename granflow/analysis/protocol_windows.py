"""Measurement protocols cut afterwards from one run's per-interval series (issue 18, hypothesis 5).

A run of the protocol sweep (``configs/studies/low_frequency/h5_protocol.yaml``) measures from
its first step, with no settling, for 276 base periods T. A protocol is a window of that
measurement: whole output intervals from ``start`` to ``end`` base periods after the
measurement began (``CYCLE_WINDOWS``; a window whose ends do not fall on interval boundaries,
e.g. 25.5 T where an interval is longer than T / 2, cannot be cut and is left out), or from
``start`` until a replica's N-th grain–base interaction has begun (``COLLISION_WINDOWS``, the
paper's "N grain–base collisions": interactions as ``collision_typing`` groups them, from its
``interaction_start`` and ``interaction_replica``; left out when a replica has fewer).

The flux of a window is the mean of the per-interval fluxes inside it (the intervals are of one
length): the gross flux from ``heat_flux``'s ``heat_flux_per_replica``, the net flux from
``flux_estimators``' ``net_heat_flux_per_interval_per_replica``. Each is computed per replica;
the window's value is their mean and its error their scatter over √R. Times in s, fluxes in
W m⁻².
"""
import math
from pathlib import Path

import numpy as np
import yaml

from granflow.errors import InputError
from granflow.io.netcdf_reader import read_dataset

CYCLE_WINDOWS = {
    # label: (start, end) in base periods from the start of the measurement
    "no settling, 25 T": (0.0, 25.0),
    "no settling, 25.5 T": (0.0, 25.5),
    "no settling, 250 T": (0.0, 250.0),
    "settled 25 T, 250 T (reference)": (25.0, 275.0),
    "settled 25 T, 250.5 T": (25.0, 275.5),
}
"""The protocols cut by base periods."""

COLLISION_WINDOWS = {
    # label: (start in base periods, grain-base interactions per replica)
    "no settling, 500 collisions": (0.0, 500),
    "settled 25 T, 200 collisions": (25.0, 200),
    "settled 25 T, 500 collisions": (25.0, 500),
}
"""The protocols cut by a number of grain–base interactions. 10⁶, the paper's, is out of reach;
these fit the 100 Hz point the figures divide by (a 40-grain bed has about 280 interactions a
second at 100 Hz, about 770 in the sweep's 276 periods), and are the paper's kind of window: a
fixed count is fewer periods at low frequency (500 are 18 T at 15 Hz, 180 T at 100 Hz)."""

SERIES = {"gross_heat_flux": "heat_flux", "net_heat_flux": "net_heat_flux_per_interval"}
"""Estimator: the run file's per-interval series of it (``_per_replica`` with replicas)."""

_TOLERANCE = 1e-6
"""Relative distance from a whole number of intervals still taken as whole."""


def run_windows(path, estimator="gross_heat_flux"):
    """{window label: (flux, error)} of the run file ``path`` for ``estimator`` (a key of
    ``SERIES``), every window of ``CYCLE_WINDOWS`` and ``COLLISION_WINDOWS`` it can cut."""
    if estimator not in SERIES:
        raise InputError(f"{estimator}: windows are cut for {', '.join(SERIES)} only")
    series_name = SERIES[estimator]
    names = (series_name, f"{series_name}_per_replica", "interaction_start", "interaction_replica")
    attributes, variables = read_dataset(path, names)
    if series_name not in variables:
        raise InputError(f"{path}: no {series_name} (run it with the "
                         f"{'heat_flux' if estimator == 'gross_heat_flux' else 'flux_estimators'} diagnostic)")
    config = yaml.safe_load(attributes.get("config", "")) or {}
    period = 1.0 / float(config["driver"]["frequency"])
    interval = float(config["output"]["interval"])
    measured_from = float(config["run"]["settle"])
    flux = variables.get(f"{series_name}_per_replica", variables[series_name]).value
    flux = np.atleast_2d(np.asarray(flux, dtype=float))  # (replica, interval)
    windows = {}
    for label, (start, end) in CYCLE_WINDOWS.items():
        bounds = [_whole_intervals(cycles * period / interval) for cycles in (start, end)]
        if None not in bounds and bounds[1] <= flux.shape[1]:
            windows[label] = _mean_over_replicas([row[bounds[0]:bounds[1]] for row in flux])
    if "interaction_start" in variables:
        starts = np.asarray(variables["interaction_start"].value, dtype=float) - measured_from
        replicas = np.asarray(variables["interaction_replica"].value, dtype=int) if "interaction_replica" in \
            variables else np.zeros(len(starts), dtype=int)
        for label, (start, count) in COLLISION_WINDOWS.items():
            first = _whole_intervals(start * period / interval)
            ends = [_collision_end(starts[replicas == r], start * period, count, interval) for r in range(len(flux))]
            if first is not None and all(end is not None and end <= flux.shape[1] for end in ends):
                windows[label] = _mean_over_replicas([row[first:end] for row, end in zip(flux, ends)])
    return windows


def _whole_intervals(count):
    """``count`` as an int if it is a whole number of intervals, else None."""
    nearest = round(count)
    return int(nearest) if abs(count - nearest) <= _TOLERANCE * max(1.0, abs(count)) else None


def _collision_end(starts, begin, count, interval):
    """The end (an interval index) of the window from ``begin`` (s into the measurement) that
    holds the first ``count`` interactions begun from then; None if there are fewer."""
    later = np.sort(starts[starts >= begin - _TOLERANCE * interval])
    if len(later) < count:
        return None
    return int(math.floor(later[count - 1] / interval)) + 1


def _mean_over_replicas(rows):
    """(mean over replicas of each one's mean, the replicas' scatter / √R; NaN for one)."""
    means = np.array([np.mean(row) for row in rows])
    error = float(np.std(means, ddof=1) / np.sqrt(len(means))) if len(means) > 1 else math.nan
    return float(np.mean(means)), error


def summary_windows(summary, table, estimator="gross_heat_flux"):
    """{row of the sweep summary ``table`` (read from ``summary``): ``run_windows`` of its point's
    run file next to the summary}; a point whose file is missing is an InputError."""
    windows = {}
    for row in range(len(table["name"])):
        run = Path(summary).with_name(f"{table['name'][row]}{Path(summary).suffix}")
        if not run.is_file():
            raise InputError(f"{summary}: the run file of point {table['name'][row]} is missing ({run})")
        windows[row] = run_windows(run, estimator)
    return windows

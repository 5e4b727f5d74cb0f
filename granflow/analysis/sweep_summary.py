"""A sweep's summary: one row per point, a column per swept value and per scalar result.

The result columns are asked of the components a point's run config names, in this order: the
driver's ``summary()`` names, each diagnostic's ``summary_columns()``, then the run's own
(``granflow.run_summary.RUN_COLUMNS``). The summary holds the union over the points; a point without a column has it
missing (NaN, a masked integer, an empty CSV cell), so a plugin diagnostic's columns appear with
no change here. The summary is written by the writer component of the points' ``output.format``
(netCDF: ``summary.nc``, dimension ``point``, CF ``units`` and ``long_name``) and as
``summary.csv``, each to a temporary name and renamed.
"""
import csv
import math
import os
import re
from pathlib import Path

import attrs
import numpy as np
import yaml

from granflow.analysis.sweep import format_value
from granflow.run_summary import RUN_COLUMNS
from granflow.variable import Column, Variable

SUMMARY = "summary"
"""Stem of the summary files (``summary.nc``, ``summary.csv``) in the sweep's directory."""


PARAMETER_UNITS = {"driver.frequency": "Hz", "driver.rms_velocity": "m s-1", "driver.amplitude": "m",
                   "driver.phase": "rad", "grains.radius": "m", "grains.mass": "kg", "grains.count": "1",
                   "cell.radius": "m", "run.dt": "s", "run.duration": "s", "run.settle": "s", "run.seed": "1"}
"""CF units of commonly swept keys (other swept keys are described as SI, without ``units``)."""

SWEPT_KEY = "swept_key"
"""The attribute of a summary variable whose column name is not a CF variable name (a swept key
path such as ``driver.frequency``, written as ``driver_frequency``): the column's name."""

WALL_TIME = "wall_time"
"""The column of a point's wall-clock run time (s)."""


def result_columns(config):
    """The Columns of the scalar results of a run of the validated config ``config``."""
    driver = [Column(name, "i4" if isinstance(value, (int, np.integer)) else "f8", units, long_name)
              for name, (value, units, long_name) in config.driver.summary().items()]
    diagnostics = [column for diagnostic in config.diagnostics for column in type(diagnostic).summary_columns()]
    return [*driver, *diagnostics, *RUN_COLUMNS]


def point_result_columns(points):
    """The result Columns of any of ``points`` (``granflow.analysis.sweep.Point``; the invalid
    ones have none), each name once, in the order they first appear."""
    results = {}
    for point in points:
        for column in result_columns(point.config) if point.config is not None else ():
            results.setdefault(column.name, column)
    return list(results.values())


def summary_columns(sweep, results):
    """The Columns of the summary of ``sweep`` whose points have the result Columns ``results``."""
    columns = [Column("point", "i4", "1", "index of the point in the sweep"),
               Column("name", "str", "1", "name of the point's run file (without its extension)")]
    if sweep.variants:
        columns.append(Column("variant", "str", "1", "name of the variant"))
    for key, values in sweep.parameters.items():
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
        units = PARAMETER_UNITS.get(key, "")
        columns.append(Column(key, "f8" if numeric else "str", units,
                              f"swept value of {key}" + ("" if units else " (SI units of the run config)")))
    columns += [Column("seed", "i4", "1", "run.seed"),
                Column("frequency", "f8", "Hz", "base frequency (1 / base period)"),
                Column("grain_radius", "f8", "m", "grain radius (species: count-weighted mean of their radii)")]
    return columns + [*results,
                      Column(WALL_TIME, "f8", "s", "wall-clock time of the run"),
                      Column("status", "str", "1", "done or failed"),
                      Column("message", "str", "1", "why the point failed (empty if done)")]


def summary_row(point, results, error):
    """The row of ``point``: its values, ``results`` (name -> value of its run file, None for a
    failed point) and ``error`` (None, or why it failed)."""
    row = {"point": point.index, "name": point.name, "variant": point.variant or "", **point.values,
           "status": "failed" if error else "done", "message": error or ""}
    if point.config is not None:
        row.update(seed=point.config.run.seed, frequency=1.0 / point.period, grain_radius=point.config.grains.mean_radius)
    row.update(results or {})
    return row


def column_source(name):
    """The name of the registered diagnostic whose summary column is ``name``, or None."""
    from granflow.registry import get_registry

    return next((component.name for component in get_registry().components("diagnostic")
                 if any(column.name == name for column in component.cls.summary_columns())), None)


def summary_attributes(sweep):
    """The global attributes of the summary of ``sweep`` (text)."""
    from granflow._version import __version__

    return {"title": "granflow parameter sweep", "Conventions": "CF-1.8", "source": f"granflow {__version__}",
            "history": f"granflow {__version__}: granflow sweep", "base_config": sweep.base, "parameters": " ".join(sweep.parameters),
            "sweep": yaml.safe_dump(attrs.asdict(sweep, recurse=True), sort_keys=False)}


@attrs.frozen
class Summary:
    """A written summary: its ``rows`` (dicts keyed by column name), ``columns`` and the
    ``paths`` of its two files (the writer's, then the CSV)."""

    rows: list
    columns: list
    paths: tuple


def write_summary(rows, columns, directory, attributes, writer):
    """Write ``rows`` (dicts keyed by the names of ``columns``; a missing key is a missing
    value) with the Writer instance ``writer`` and as CSV into ``directory``; the Summary."""
    directory = Path(directory)
    paths = directory / f"{SUMMARY}{writer.extension}", directory / f"{SUMMARY}.csv"
    table = {column.name: [_cell(row.get(column.name), column.kind) for row in rows] for column in columns}
    writer.write_dataset(paths[0], {variable_name(column.name): Variable(
        _array(table[column.name], column.kind), column.units, column.long_name, ("point",),
        {} if variable_name(column.name) == column.name else {SWEPT_KEY: column.name}) for column in columns},
                         attributes)
    partial = paths[1].with_name(paths[1].name + ".part")
    with open(partial, "w", newline="", encoding="utf-8") as handle:
        table_writer = csv.writer(handle)
        table_writer.writerow(table)
        table_writer.writerows(zip(*table.values()))
    os.replace(partial, paths[1])
    return Summary(rows, columns, paths)


def variable_name(column):
    """The summary file's variable name of the column ``column``: CF 2.3 names are letters,
    digits and underscores, so each other character (the dots of a swept key) becomes ``_``."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", column)
    return name if name[:1].isalpha() else f"v_{name}"


def _cell(value, kind):
    """A value as its column holds it: text, an int or None, a float (NaN if missing)."""
    if kind == "str":
        return "" if value is None else format_value(value)
    if kind == "i4":
        return None if value is None else int(value)
    return math.nan if value is None else float(value)


def _array(cells, kind):
    """The cells of one column as the array its Variable holds (missing integers masked)."""
    if kind == "i4":
        missing = [cell is None for cell in cells]
        return np.ma.masked_array([0 if cell is None else cell for cell in cells], mask=missing, dtype=np.int32)
    return np.array(cells, dtype=object if kind == "str" else float)

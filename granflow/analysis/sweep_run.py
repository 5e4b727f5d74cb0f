"""Running a sweep's points (``granflow.analysis.sweep``): one run, and one file, per point.

Each point runs into ``<name><extension>.part`` through the writer component of its
``output.format``, renamed once complete. Run again, a sweep skips every point whose file exists
and was written from the same resolved config (the file's ``config`` attribute), so an
interrupted sweep resumes and an edited one reruns what changed. A point that fails (an invalid
value, a NumericalError, any exception) is recorded with its message; the others go on. Points
run longest base period first, on a local pool of spawned processes or a dask.distributed
cluster; the files are read back through the same writer for the summary
(``granflow.analysis.sweep_summary``).
"""
import concurrent.futures
import contextlib
import math
import multiprocessing
import os
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from granflow.analysis.sweep import expand, one_line
from granflow.analysis.sweep_summary import (WALL_TIME, point_result_columns, summary_attributes, summary_columns,
                                             summary_row, write_summary)
from granflow.config.schema import config_from_dict
from granflow.errors import ConfigError, InputError
from granflow.io.layout import config_text, same_computation

WALL_TIME_ATTRIBUTE = "sweep_wall_time"
"""Global attribute of a point's file: the wall-clock time of its run, s."""


def writer_of(points):
    """The Writer class of the ``output.format`` the valid ``points`` share (netcdf if none is
    valid); a ConfigError if they differ, an InputError if it is not registered."""
    from granflow.registry import get_registry

    formats = sorted({point.config.output.format for point in points if point.config is not None})
    if len(formats) > 1:
        raise ConfigError("output.format", f"the points of a sweep need one format, got {', '.join(formats)}")
    try:
        return get_registry().get("writer", formats[0] if formats else "netcdf")
    except InputError as exc:
        raise ConfigError("output.format", str(exc)) from None


def is_finished(writer, path, config):
    """Whether ``path`` is a complete run file written from ``config`` (``writer``: a Writer), its
    thread count aside (``granflow.io.layout.NEUTRAL_SETTINGS``)."""
    if not path.is_file():
        return False
    try:
        attributes, _ = writer.read_dataset(path, ())
    except InputError:
        return False
    return same_computation(attributes.get("config", ""), config_text(config))


def run_point(data, path):
    """Run the config ``data`` (plain data; ``run.threads: auto`` is one thread) into the file
    ``path`` (via ``path``.part, renamed when complete, with the wall time in s as the attribute
    ``WALL_TIME_ATTRIBUTE``).
    Returns (None, or the one-line message of the exception that stopped it; the messages of
    the warnings it raised)."""
    from granflow.simulation import Simulation

    if data["run"].get("threads", "auto") == "auto":  # one thread: the sweep runs a point per core
        data = {**data, "run": {**data["run"], "threads": 1}}
    path = Path(path)
    partial = path.with_name(path.name + ".part")
    started = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            simulation = Simulation(config_from_dict(data))
            simulation.run(output=partial, progress=False)
            writer = simulation.registry.get("writer", simulation.config.output.format)()
            writer.add_attributes(partial, {WALL_TIME_ATTRIBUTE: time.perf_counter() - started})
            os.replace(partial, path)
            error = None
        except Exception as exc:  # a failed point is reported, the sweep goes on
            partial.unlink(missing_ok=True)
            error = one_line(exc)
    return error, [str(warning.message) for warning in caught]


def read_point(writer, path, names):
    """{name: value (None if the run did not produce it) for each of ``names``, WALL_TIME: s}
    of the run file ``path``, read with the Writer ``writer``."""
    attributes, variables = writer.read_dataset(path, names)
    values = {name: _scalar(variables[name].value) if name in variables else None for name in names}
    values[WALL_TIME] = float(attributes.get(WALL_TIME_ATTRIBUTE, math.nan))
    return values


def _scalar(value):
    """A 0-d array as a Python number; None if it is masked (missing)."""
    return None if np.ma.is_masked(value) else np.asarray(value).item()


def wall_time_line(values):
    """The default line of a finished point (``values``: its results): its wall time."""
    return f"done ({values[WALL_TIME]:.1f} s)"


def run_sweep(sweep, directory, workers=None, scheduler=None, extra=(), progress=None, report=print,
              describe=wall_time_line):
    """Run every unfinished point of ``sweep`` into ``directory``, longest base period first, on
    a local process pool of ``workers`` (default: the CPU count) or, with ``scheduler`` (an
    address), on a dask.distributed cluster (``directory`` must then be shared with its workers);
    write the summary. ``report`` gets one line per point, ending in ``describe(values)`` of a
    finished one (values: its results, name -> value or None, and WALL_TIME); ``progress``
    shows a tqdm bar (None: on a terminal). Returns the ``sweep_summary.Summary``."""
    from tqdm import tqdm

    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise InputError(f"{directory}: exists and is not a directory (a sweep writes its runs and summary into one)")
    points = expand(sweep, extra)
    writer = writer_of(points)()
    results = point_result_columns(points)
    names = [column.name for column in results]
    directory.mkdir(parents=True, exist_ok=True)

    def file_of(point):
        return directory / f"{point.name}{writer.extension}"

    errors = {point.index: point.error for point in points if point.error}
    valid = [point for point in points if point.config is not None]
    todo = sorted((p for p in valid if not is_finished(writer, file_of(p), p.config)), key=lambda p: -p.period)
    report(f"{len(points)} points: {len(todo)} to run, {len(valid) - len(todo)} already done, {len(errors)} invalid")
    for point in points:
        if point.error:
            report(f"{point.name}: failed: {point.error}")
    enabled = sys.stderr.isatty() if progress is None else progress
    with tqdm(total=len(todo), unit="point", disable=not enabled) as bar:
        say = bar.write if enabled else report
        finished = _execute(todo, file_of, workers or os.cpu_count() or 1, scheduler)
        for done, (point, error, messages, running) in enumerate(finished, start=1):
            if error:
                errors[point.index] = error
            bar.update()
            bar.set_postfix(running=running, failed=len(errors))
            line = f"failed: {error}" if error else describe(read_point(writer, file_of(point), names))
            say(f"[{done}/{len(todo)}] {point.name}: {line}")
            for message in messages:
                say(f"  warning: {message}")
    rows = [summary_row(point, None if point.index in errors else read_point(writer, file_of(point), names),
                        errors.get(point.index)) for point in points]
    return write_summary(rows, summary_columns(sweep, results), directory, summary_attributes(sweep), writer)


def _execute(points, file_of, workers, scheduler):
    """Run ``points`` in their order (the first gets the highest dask priority) into their
    ``file_of(point)``; yields (point, error or None, warning messages, points still running)
    as each finishes."""
    if not points:
        return
    with _executor(workers, scheduler) as (submit, completed, slots):
        futures = {submit(len(points) - rank, run_point, point.data, str(file_of(point))): point
                   for rank, point in enumerate(points)}
        for done, future in enumerate(completed(futures), start=1):
            try:
                error, messages = future.result()
            except Exception as exc:  # the worker itself died
                error, messages = one_line(exc), []
            yield futures[future], error, messages, min(slots, len(points) - done)


@contextlib.contextmanager
def _executor(workers, scheduler):
    """(submit(priority, fn, *args) -> future, as_completed, slots) of a local process pool
    (spawned workers: no state inherited from the parent; the submission order is the running
    order) or of a dask.distributed client (higher priority first)."""
    if scheduler is None:
        context = multiprocessing.get_context("spawn")
        with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
            yield (lambda priority, fn, *args: pool.submit(fn, *args)), concurrent.futures.as_completed, workers
        return
    try:
        import distributed
    except ImportError:
        raise InputError("--scheduler needs dask.distributed: pip install 'granflow[dask]'") from None
    try:
        client = distributed.Client(scheduler, timeout=10)
    except OSError as exc:
        raise InputError(f"--scheduler {scheduler}: cannot connect: {exc}") from None
    with client:
        yield ((lambda priority, fn, *args: client.submit(fn, *args, priority=priority, pure=False)),
               distributed.as_completed, max(1, sum(client.nthreads().values())))

"""Parameter sweeps of a run config: one run, and one netCDF file, per point.

A sweep file (YAML, SI units; see ``configs/sheikh2015_sweep.yaml``)::

    base: sheikh2015.yaml                  # the run config, relative to the sweep file
    parameters:                            # dotted key -> values; the points are their product
      driver.frequency: {start: 15.0, stop: 20000.0, num: 16, spacing: log}
      # or a list [15.0, 100.0], or {start, stop, num} (spacing: linear, the default)
    variants: {r1.15: {grains.radius: 1.15e-3}}   # named override sets, crossed with the rest
    replicas: 2                            # seeds run.seed + 0, 1, ...; or seeds: [1, 2, 3]
    fixed: {driver.rms_velocity: 0.54}     # dotted key -> value, for every point
    timing:                                # per-point times from the base period T (s)
      duration: {cycles: 250, minimum: 6.0}   # run.duration = max(cycles T, minimum)
      measure: {cycles: 250, minimum: 1.0}    # heat_flux min_cycles = max(cycles T, minimum) / T
      settle: {cycles: 20, minimum: 0.5}      # run.settle = max(cycles T, minimum)
      interval: {maximum: 2.0e-3}             # output.interval = T 2^n, the largest <= maximum

A point's overrides apply in this order, a later one winning: ``fixed``, its variant, its
parameter values, its seed, the timing rules, then the ``extra`` overrides (the CLI's ``--set``).
``fixed`` and ``timing`` may not set the same key. ``run.duration`` is the ceiling of a point's
measurement; the heat_flux diagnostic stops it earlier once its relative standard error is below
its ``target_stderr``, but not before ``min_cycles`` base periods, which ``measure`` sets (a floor
in seconds as well as in cycles: at 20 kHz, 250 cycles are only 12.5 ms, too short a sample of the
bed however steady the flux looks).

The interval rule: the heat flux's standard error comes from block averages of 1, 2, 4, ...
output intervals (``granflow.diagnostics.blocking``). With interval = T 2^n, from some block
length on every block spans whole base periods, so the flux's within-cycle modulation does not
masquerade as correlation, while the frames stay at most ``maximum`` apart (at 15 Hz: T/64).

Each point runs into ``<name>.nc.part``, renamed to ``<name>.nc`` once complete. Run again, a sweep
skips every point whose file exists and was written from the same resolved config (the file's
``config`` attribute), so an interrupted sweep resumes and an edited one reruns what changed.
A point that fails (an invalid value, a NumericalError, any exception) is recorded with its
message; the others go on. The summary, ``summary.nc`` (netCDF-4, dimension ``point``, CF
``units`` and ``long_name``) and ``summary.csv``, holds one row per point (``summary_columns``).
"""
import concurrent.futures
import contextlib
import copy
import csv
import itertools
import math
import multiprocessing
import os
import re
import sys
import time
import warnings
from pathlib import Path

import attrs
import numpy as np
import yaml

from granflow.config.fields import choice, join, number, parse_number, section, structure, text
from granflow.config.loader import apply_override, read_yaml
from granflow.config.schema import config_from_dict
from granflow.diagnostics.collision_types import COLLISION_TYPES
from granflow.errors import ConfigError, InputError
from granflow.io.layout import config_text

SUMMARY = "summary"
"""Stem of the summary files (``summary.nc``, ``summary.csv``) in the sweep's directory."""


@attrs.frozen
class Column:
    """One summary column: ``kind`` "f8" (NaN when missing), "i4" (masked when missing) or "str";
    CF ``units`` (empty: none) and ``long_name``."""

    name: str
    kind: str
    units: str
    long_name: str


RESULT_COLUMNS = (
    # run summary variables read from each point's file
    Column("base_amplitude", "f8", "m", "base amplitude a"),
    Column("base_peak_acceleration", "f8", "1", "peak base acceleration a w^2 / g (Gamma)"),
    Column("mean_heat_flux", "f8", "W m-2", "mean heat flux injected by the base per unit base area"),
    Column("mean_heat_flux_stderr", "f8", "W m-2", "standard error of mean_heat_flux (block averaging)"),
    Column("heat_flux_stderr_converged", "i4", "1", "1 if the block means decorrelated, else 0"),
    Column("grain_base_collisions", "i4", "1", "grain-base contact episodes in the measurement"),
    *(Column(f"fraction_type_{kind}", "f8", "1", f"fraction of interactions of type {kind}")
      for kind in COLLISION_TYPES),
    *(Column(f"heat_flux_share_type_{kind}", "f8", "1", f"share of the base's energy input carried by type {kind} "
             "interactions") for kind in COLLISION_TYPES),
    Column("measurement_time", "f8", "s", "length of the measurement window"),
    Column("time_step", "f8", "s", "time step"),
    Column("energy_balance_residual", "f8", "1", "(base work - dissipation - energy change) / base work"),
)

PARAMETER_UNITS = {"driver.frequency": "Hz", "driver.rms_velocity": "m s-1", "driver.amplitude": "m",
                   "driver.phase": "rad", "grains.radius": "m", "grains.mass": "kg", "grains.count": "1",
                   "cell.radius": "m", "run.dt": "s", "run.duration": "s", "run.settle": "s", "run.seed": "1"}
"""CF units of commonly swept keys (other swept keys are described as SI, without ``units``)."""

TIMING_KEYS = {"duration": "run.duration", "settle": "run.settle", "interval": "output.interval"}
"""The run-config key each timing rule sets."""

_NAME_UNSAFE = re.compile(r"[^\w.=+-]")


@attrs.frozen
class ValueRange:
    """``{start, stop, num, spacing}``: ``num`` values from ``start`` to ``stop`` inclusive."""

    start: float = number(doc="first value")
    stop: float = number(doc="last value")
    num: int = number(doc="number of values", integer=True, minimum=1)
    spacing: str = choice(("linear", "log"), "linear", doc="linear or logarithmic (geometric) spacing")

    def __attrs_post_init__(self):
        if self.spacing == "log" and (self.start <= 0 or self.stop <= 0):
            raise ConfigError("start" if self.start <= 0 else "stop", "must be > 0 with spacing: log")

    def values(self):
        """The values as floats (np.linspace or np.geomspace)."""
        spaced = np.geomspace if self.spacing == "log" else np.linspace
        return tuple(float(value) for value in spaced(self.start, self.stop, self.num))


@attrs.frozen
class PeriodTime:
    """A time rule: ``cycles`` base periods, at least ``minimum`` s."""

    cycles: float = number(doc="number of base periods", minimum=0)
    minimum: float = number(0.0, doc="lower bound, s", minimum=0)

    def value(self, period):
        """max(cycles T, minimum) in s for base period T (s)."""
        return max(self.cycles * period, self.minimum)

    def periods(self, period):
        """The same time in base periods: max(cycles, minimum / T)."""
        return max(self.cycles, self.minimum / period)


@attrs.frozen
class IntervalRule:
    """The output-interval rule: the base period times a power of two, at most ``maximum`` s."""

    maximum: float = number(doc="longest output interval, s", minimum=0, exclusive_minimum=True)

    def value(self, period):
        """T 2^n in s, n the largest integer (of either sign) with T 2^n <= maximum."""
        return period * 2.0 ** math.floor(math.log2(self.maximum / period))


def _optional_section(cls, doc):
    return attrs.field(default=None, metadata={
        "parse": lambda value, path: None if value is None else structure(cls, value, path), "doc": doc})


@attrs.frozen
class Timing:
    """``timing``: per-point run times from the point's base period (see the module docstring)."""

    duration: PeriodTime = _optional_section(PeriodTime, "run.duration (the ceiling of the measurement)")
    measure: PeriodTime = _optional_section(PeriodTime, "the shortest measurement (heat_flux min_cycles)")
    settle: PeriodTime = _optional_section(PeriodTime, "run.settle")
    interval: IntervalRule = _optional_section(IntervalRule, "output.interval")

    def assignments(self, config):
        """[(dotted key, value)] for the validated run config ``config``."""
        rules = {key: getattr(self, name) for name, key in TIMING_KEYS.items() if getattr(self, name) is not None}
        if self.measure is None and not rules:
            return []
        period = config.driver.period
        if not (math.isfinite(period) and period > 0):
            raise ConfigError("timing", f"needs a periodic base driver (the period is {period} s)")
        assignments = [(key, rule.value(period)) for key, rule in rules.items()]
        if self.measure is not None:
            indices = [i for i, diagnostic in enumerate(config.diagnostics) if diagnostic.name == "heat_flux"]
            if not indices:
                raise ConfigError("timing.measure", "needs a heat_flux diagnostic in the run config")
            assignments += [(f"diagnostics.{i}.min_cycles", self.measure.periods(period)) for i in indices]
        return assignments


def _mapping(value, path):
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ConfigError(path, f"must be a mapping, got {type(value).__name__} {value!r}")
    return value


def _key(key, path):
    if not isinstance(key, str) or not all(key.split(".")):
        raise ConfigError(path, f"must be a dotted config key like driver.frequency, got {key!r}")
    return key


def _assignments(value, path):
    """{dotted key: any YAML value}."""
    return {_key(key, join(path, key)): item for key, item in _mapping(value, path).items()}


def _values(value, path):
    if isinstance(value, dict):
        return structure(ValueRange, value, path).values()
    if isinstance(value, list) and value:
        return tuple(value)
    raise ConfigError(path, f"must be a non-empty list or a {{start, stop, num}} range, got {value!r}")


def _parameters(value, path):
    """{dotted key: tuple of values}."""
    return {_key(key, join(path, key)): _values(item, join(path, key)) for key, item in _mapping(value, path).items()}


def _variants(value, path):
    """{name: {dotted key: value}}; names are file-name safe."""
    variants = {}
    for name, item in _mapping(value, path).items():
        if not isinstance(name, str) or _NAME_UNSAFE.search(name):
            raise ConfigError(join(path, name), "a variant name may hold letters, digits and _ . = + - only")
        variants[name] = _assignments(item, join(path, name))
    return variants


def _seeds(value, path):
    if value is None:
        return None
    if not isinstance(value, list) or not value:
        raise ConfigError(path, f"must be a non-empty list of seeds, got {value!r}")
    seeds = tuple(parse_number(seed, join(path, i), minimum=0, integer=True) for i, seed in enumerate(value))
    if len(set(seeds)) != len(seeds):
        raise ConfigError(path, f"lists a seed twice: {value!r}")
    return seeds


@attrs.frozen
class Sweep:
    """A validated sweep file (see the module docstring); ``base`` is the run config's path."""

    base: str = text(doc="run config file, relative to the sweep file")
    parameters: dict = attrs.field(factory=dict, metadata={"parse": _parameters, "doc": "dotted key -> values"})
    variants: dict = attrs.field(factory=dict, metadata={"parse": _variants, "doc": "name -> overrides"})
    seeds: tuple = attrs.field(default=None, metadata={"parse": _seeds, "doc": "run.seed values"})
    replicas: int = number(None, doc="replicas with seeds run.seed + 0 .. replicas - 1", integer=True, minimum=1,
                           optional=True)
    fixed: dict = attrs.field(factory=dict, metadata={"parse": _assignments, "doc": "dotted key -> value"})
    timing: Timing = section(Timing, doc="per-point run times")

    def __attrs_post_init__(self):
        if self.seeds is not None and self.replicas is not None:
            raise ConfigError("replicas", "give seeds or replicas, not both")
        for name, key in TIMING_KEYS.items():
            if key in self.fixed and getattr(self.timing, name) is not None:
                raise ConfigError(join("fixed", key), f"is also set by timing.{name}: give one")

    def seed_choices(self):
        """[(name part or None, seed from the config's run.seed)] of the replicas."""
        if self.seeds is not None:
            return [(f"seed={seed}", lambda _, seed=seed: seed) for seed in self.seeds]
        if self.replicas is not None and self.replicas > 1:
            return [(f"replica={r}", lambda seed, r=r: seed + r) for r in range(self.replicas)]
        return [(None, None)]


def load_sweep(path):
    """The validated Sweep of a YAML file, ``base`` resolved against the file's folder."""
    sweep = structure(Sweep, read_yaml(path))
    base = Path(path).parent / sweep.base
    if not base.is_file():
        raise ConfigError("base", f"no such run config: {base}")
    return attrs.evolve(sweep, base=str(base))


@attrs.define
class Point:
    """One run of a sweep: ``index`` in the sweep's order, its file's ``name`` (no suffix), its
    ``variant`` (None without variants) and parameter ``values``; ``data`` the resolved plain
    config data and ``config`` the validated Config, or ``error`` if the config is invalid."""

    index: int
    name: str
    variant: object
    values: dict
    data: dict = None
    config: object = None
    error: str = None

    @property
    def period(self):
        """The base period in s (NaN for an invalid config)."""
        return self.config.driver.period if self.config is not None else math.nan


def expand(sweep, extra=()):
    """Every Point of ``sweep`` (``extra``: "dotted.key=value" overrides applied last)."""
    base = read_yaml(sweep.base)
    if not isinstance(base, dict):
        raise InputError(f"{sweep.base}: the config must be a mapping of sections")
    variants = list(sweep.variants.items()) or [(None, {})]
    grid = itertools.product(*[[(key, value) for value in values] for key, values in sweep.parameters.items()])
    combinations = itertools.product(variants, list(grid), sweep.seed_choices())
    points = []
    for index, ((variant, overrides), values, (seed_name, seed)) in enumerate(combinations):
        values = dict(values)
        parts = [f"point_{index:03d}", variant, *(f"{key}={_format(value)}" for key, value in values.items()),
                 seed_name]
        point = Point(index, _NAME_UNSAFE.sub("-", "_".join(part for part in parts if part)), variant, values)
        try:
            point.data, point.config = _resolve(sweep, base, [*overrides.items(), *values.items()], seed, extra)
        except InputError as exc:
            point.error = _one_line(exc)
        points.append(point)
    return points


def _resolve(sweep, base, assignments, seed, extra):
    """(plain data, Config) of one point: the overrides, then the seed and the timing rules,
    which need the config's run.seed and base period, then ``extra`` again."""
    data = copy.deepcopy(base)
    for key, value in [*sweep.fixed.items(), *assignments]:
        _assign(data, key, value)
    for assignment in extra:
        apply_override(data, assignment)
    config = config_from_dict(copy.deepcopy(data))
    late = sweep.timing.assignments(config)
    if seed is not None:
        late.append(("run.seed", seed(config.run.seed)))
    if not late:
        return data, config
    for key, value in late:
        _assign(data, key, value)
    for assignment in extra:
        apply_override(data, assignment)
    return data, config_from_dict(copy.deepcopy(data))


def _assign(data, key, value):
    """Set dotted ``key`` to the plain value ``value`` in nested plain data."""
    apply_override(data, f"{key}={yaml.safe_dump(value, default_flow_style=True)}")


def _format(value):
    """A value as it appears in a file name or a text column."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return f"{value:.6g}"
    if isinstance(value, str):
        return value
    return yaml.safe_dump(value, default_flow_style=True, width=math.inf).strip()


def is_finished(path, config):
    """Whether ``path`` is a complete run file written from ``config``."""
    import netCDF4

    if not path.is_file():
        return False
    try:
        with netCDF4.Dataset(path) as ds:
            return getattr(ds, "config", None) == config_text(config)
    except OSError:
        return False


def run_point(data, path):
    """Run the config ``data`` (plain data) into the netCDF file ``path`` (via ``path``.part,
    renamed when complete, with the wall time in s as attribute ``sweep_wall_time``).
    Returns (None, or the one-line message of the exception that stopped it; the messages of
    the warnings it raised)."""
    import netCDF4

    from granflow.simulation import Simulation

    path = Path(path)
    partial = path.with_name(path.name + ".part")
    started = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            Simulation(config_from_dict(data)).run(output=partial, progress=False)
            with netCDF4.Dataset(partial, "a") as ds:
                ds.sweep_wall_time = time.perf_counter() - started
            os.replace(partial, path)
            error = None
        except Exception as exc:  # a failed point is reported, the sweep goes on
            partial.unlink(missing_ok=True)
            error = _one_line(exc)
    return error, [str(warning.message) for warning in caught]


def _one_line(exc):
    return " ".join(f"{type(exc).__name__}: {exc}".split())


def read_point(path):
    """{RESULT_COLUMNS name: value (None if the run did not produce it), "wall_time": s} of a run file."""
    import netCDF4

    with netCDF4.Dataset(path) as ds:
        ds.set_auto_mask(False)
        values = {c.name: ds[c.name][...].item() if c.name in ds.variables else None for c in RESULT_COLUMNS}
        values["wall_time"] = float(getattr(ds, "sweep_wall_time", math.nan))
    return values


def run_sweep(sweep, directory, workers=None, scheduler=None, extra=(), progress=None, report=print):
    """Run every unfinished point of ``sweep`` into ``directory``, longest base period first, on
    a local process pool of ``workers`` (default: the CPU count) or, with ``scheduler`` (an
    address), on a dask.distributed cluster (``directory`` must then be shared with its workers);
    write the summary. ``report`` gets one line per point; ``progress`` shows a tqdm bar (None:
    on a terminal). Returns the summary rows (dicts keyed by column name)."""
    from tqdm import tqdm

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    points = expand(sweep, extra)
    errors = {point.index: point.error for point in points if point.error}
    valid = [point for point in points if point.config is not None]
    todo = sorted((p for p in valid if not is_finished(directory / f"{p.name}.nc", p.config)), key=lambda p: -p.period)
    report(f"{len(points)} points: {len(todo)} to run, {len(valid) - len(todo)} already done, {len(errors)} invalid")
    for point in points:
        if point.error:
            report(f"{point.name}: failed: {point.error}")
    enabled = sys.stderr.isatty() if progress is None else progress
    with tqdm(total=len(todo), unit="point", disable=not enabled) as bar:
        say = bar.write if enabled else report
        finished = _execute(todo, directory, workers or os.cpu_count() or 1, scheduler)
        for done, (point, error, messages, running) in enumerate(finished, start=1):
            if error:
                errors[point.index] = error
            bar.update()
            bar.set_postfix(running=running, failed=len(errors))
            say(f"[{done}/{len(todo)}] {point.name}: " + (
                f"failed: {error}" if error else _result_line(read_point(directory / f"{point.name}.nc"))))
            for message in messages:
                say(f"  warning: {message}")
    rows = [_row(point, directory, errors.get(point.index)) for point in points]
    write_summary(rows, summary_columns(sweep), directory, _summary_attributes(sweep))
    return rows


def _execute(points, directory, workers, scheduler):
    """Run ``points`` in their order (the first gets the highest dask priority); yields
    (point, error or None, warning messages, points still running) as each finishes."""
    if not points:
        return
    with _executor(workers, scheduler) as (submit, completed, slots):
        futures = {submit(len(points) - rank, run_point, point.data, str(directory / f"{point.name}.nc")): point
                   for rank, point in enumerate(points)}
        for done, future in enumerate(completed(futures), start=1):
            try:
                error, messages = future.result()
            except Exception as exc:  # the worker itself died
                error, messages = _one_line(exc), []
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


def _result_line(values):
    def show(name, spec):
        return "n/a" if values[name] is None else format(values[name], spec)

    return (f"q = {show('mean_heat_flux', '.4g')} ± {show('mean_heat_flux_stderr', '.2g')} W m-2, "
            f"{show('grain_base_collisions', 'd')} collisions, {show('measurement_time', '.3g')} s measured "
            f"({values['wall_time']:.1f} s)")


def summary_columns(sweep):
    """The Columns of the summary of ``sweep``, in order."""
    columns = [Column("point", "i4", "1", "index of the point in the sweep"),
               Column("name", "str", "1", "name of the point's run file (without .nc)")]
    if sweep.variants:
        columns.append(Column("variant", "str", "1", "name of the variant"))
    for key, values in sweep.parameters.items():
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
        units = PARAMETER_UNITS.get(key, "")
        columns.append(Column(key, "f8" if numeric else "str", units,
                              f"swept value of {key}" + ("" if units else " (SI units of the run config)")))
    columns += [Column("seed", "i4", "1", "run.seed"),
                Column("frequency", "f8", "Hz", "base frequency (1 / base period)"),
                Column("grain_radius", "f8", "m", "grain radius")]
    return columns + [*RESULT_COLUMNS,
                      Column("wall_time", "f8", "s", "wall-clock time of the run"),
                      Column("status", "str", "1", "done or failed"),
                      Column("message", "str", "1", "why the point failed (empty if done)")]


def _row(point, directory, error):
    row = {"point": point.index, "name": point.name, "variant": point.variant or "", **point.values,
           "status": "failed" if error else "done", "message": error or ""}
    if point.config is not None:
        row.update(seed=point.config.run.seed, frequency=1.0 / point.period, grain_radius=point.config.grains.radius)
    if not error:
        row.update(read_point(directory / f"{point.name}.nc"))
    return row


def _summary_attributes(sweep):
    from granflow._version import __version__

    return {"title": "granflow parameter sweep", "Conventions": "CF-1.8", "source": f"granflow {__version__}",
            "base_config": sweep.base, "parameters": " ".join(sweep.parameters),
            "sweep": yaml.safe_dump(attrs.asdict(sweep, recurse=True), sort_keys=False)}


def write_summary(rows, columns, directory, attributes):
    """Write ``rows`` as ``summary.nc`` (netCDF-4, dimension ``point``, each written to a
    temporary name and renamed) and ``summary.csv`` in ``directory``; returns both paths."""
    import netCDF4

    directory = Path(directory)
    paths = directory / f"{SUMMARY}.nc", directory / f"{SUMMARY}.csv"
    partial = [path.with_name(path.name + ".part") for path in paths]
    table = {column.name: [_cell(row.get(column.name), column.kind) for row in rows] for column in columns}
    with netCDF4.Dataset(partial[0], "w", format="NETCDF4") as ds:
        ds.setncatts(attributes)
        ds.createDimension("point", len(rows))
        for column in columns:
            dtype = str if column.kind == "str" else column.kind
            fill = {"fill_value": np.nan} if column.kind == "f8" else {}
            variable = ds.createVariable(column.name, dtype, ("point",), **fill)
            variable.long_name = column.long_name
            if column.units:
                variable.units = column.units
            values = table[column.name]
            if column.kind == "i4":
                values = np.ma.masked_array([v or 0 for v in values], mask=[v is None for v in values])
            variable[:] = np.array(values, dtype=object) if column.kind == "str" else values
    with open(partial[1], "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow([column.name for column in columns])
        writer.writerows(zip(*table.values()))
    for done, path in zip(partial, paths):
        os.replace(done, path)
    return paths


def _cell(value, kind):
    if kind == "str":
        return "" if value is None else _format(value)
    if kind == "i4":
        return None if value is None else int(value)
    return math.nan if value is None else float(value)

"""Run a parameter sweep: one run and netCDF file per point, a summary netCDF and CSV.

The sweep file names a base run config and what to vary (see granflow.analysis.sweep and
configs/sheikh2015_sweep.yaml). Finished points are skipped when the sweep is run again; a failed
point is reported and the others go on. Exit code 3 if any point failed.
"""
import math


def add_arguments(parser):
    parser.add_argument("config", help="YAML sweep file")
    parser.add_argument("-o", "--output", required=True, metavar="DIR", help="directory for the runs and the summary")
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="local worker processes (default: the CPU count)")
    parser.add_argument("--scheduler", metavar="ADDRESS", help="run on this dask.distributed scheduler instead "
                        "(e.g. tcp://127.0.0.1:8786; DIR must be shared with its workers)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a run-config value for every point, after the sweep's own (repeatable)")
    parser.add_argument("--progress", action="store_true", default=None,
                        help="show a progress bar (default: on a terminal)")


def main(args):
    import time

    from granflow.analysis.sweep import SUMMARY, load_sweep, run_sweep
    from granflow.errors import InputError

    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers: must be at least 1, got {args.workers}")
    started = time.perf_counter()
    rows = run_sweep(load_sweep(args.config), args.output, workers=args.workers, scheduler=args.scheduler,
                     extra=args.overrides, progress=args.progress)
    print(format_table(rows))
    failed = sum(row["status"] == "failed" for row in rows)
    print(f"wrote {args.output}/{SUMMARY}.nc and {SUMMARY}.csv: {len(rows) - failed} of {len(rows)} points done "
          f"({time.perf_counter() - started:.1f} s)")
    return 3 if failed else 0


def format_table(rows):
    """The headline columns of the summary rows as an aligned text table."""
    from granflow.diagnostics.collision_types import COLLISION_TYPES

    header = ("point", "f (Hz)", "a (m)", "Gamma", "q (W m-2)", "± se", "coll.", "I", "II", "ext II", "T (s)", "status")
    lines = []
    for row in rows:
        get = row.get
        lines.append((row["name"], f"{get('frequency', math.nan):.5g}", f"{get('base_amplitude', math.nan):.3g}",
                      f"{get('base_peak_acceleration', math.nan):.3g}", f"{get('mean_heat_flux', math.nan):.4g}",
                      f"{get('mean_heat_flux_stderr', math.nan):.2g}", f"{get('grain_base_collisions', math.nan):.0f}",
                      *(f"{get(f'fraction_type_{kind}', math.nan):.3f}" for kind in COLLISION_TYPES),
                      f"{get('measurement_time', math.nan):.3g}", row["status"]))
    widths = [max(len(cells[k]) for cells in [header, *lines]) for k in range(len(header))]
    return "\n".join("  ".join(cell.rjust(width) if k else cell.ljust(width) for k, (cell, width)
                               in enumerate(zip(cells, widths))) for cells in [header, *lines])

"""Draw the study's figures as PNG files: flux against frequency, trajectories, contact laws.

  granflow plot flux SUMMARY.nc [SUMMARY.nc ...] -o fig1.png     Fig. 1 from sweep summaries
  granflow plot trajectories RUN.nc -o fig5.png [--cycles 3]      Fig. 5 from one run's file
  granflow plot contact-laws SUMMARY.nc -o laws.png               the variants of a sweep side by side
"""


def add_arguments(parser):
    figures = parser.add_subparsers(dest="figure", required=True, metavar="FIGURE")
    flux = figures.add_parser("flux", help="Fig. 1: heat flux against base frequency (log axis), with error bars")
    flux.add_argument("summaries", nargs="+", metavar="SUMMARY.nc", help="summary.nc of one or more sweeps")
    trajectories = figures.add_parser("trajectories", help="Fig. 5: grain and base heights over a few base periods")
    trajectories.add_argument("run", metavar="RUN.nc", help="netCDF file of a run (with collision_typing)")
    trajectories.add_argument("--cycles", type=float, default=3.0, help="base periods shown (default: %(default)s)")
    trajectories.add_argument("--start", type=float, default=None,
                              help="first time shown, s (default: the first frame)")
    laws = figures.add_parser("contact-laws", help="flux, granular temperature and collision types per variant")
    laws.add_argument("summary", metavar="SUMMARY.nc", help="summary.nc of a sweep with variants")
    for sub in (flux, trajectories, laws):
        sub.add_argument("-o", "--output", required=True, metavar="OUT.png", help="PNG file to write")


def main(args):
    from pathlib import Path

    from granflow.errors import InputError

    inputs = getattr(args, "summaries", None) or [getattr(args, "run", None) or args.summary]
    for path in inputs:
        if not Path(path).is_file():
            raise InputError(f"{path}: no such file")
    try:
        from granflow.analysis import plots
    except ImportError:
        raise InputError("granflow plot needs matplotlib: pip install 'granflow[plot]'") from None
    if args.figure == "flux":
        written = plots.plot_flux(args.summaries, args.output)
    elif args.figure == "trajectories":
        written = plots.plot_trajectories(args.run, args.output, cycles=args.cycles, start=args.start)
    else:
        written = plots.plot_contact_laws(args.summary, args.output)
    print(f"wrote {written}")
    return 0

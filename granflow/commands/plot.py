"""Draw the study's figures: flux against frequency, trajectories, contact laws, single particle.

  granflow plot flux SUMMARY.nc [SUMMARY.nc ...] -o fig1.png     Fig. 1 from sweep summaries
  granflow plot low-frequency SUMMARY.nc [...] -o lf.png [--estimator NAME ...] [--reference 100]
                                                                  q(f) / q(100 Hz) per estimator, and
                                                                  the extended type II fraction
  granflow plot protocol SUMMARY.nc -o protocol.png [--estimator gross_heat_flux|net_heat_flux]
                                                                  the same per measurement window cut
                                                                  from a protocol sweep's run files
  granflow plot trajectories RUN.nc -o fig5.png [--cycles 3] [--replica 0]
                                                                  Fig. 5 from one run's file
  granflow plot contact-laws SUMMARY.nc -o laws.png               the variants of a sweep side by side
  granflow plot contact-models SUMMARY.nc -o models.png           flux and dissipation split per variant
  granflow plot single-particle SP.nc -o DIR                      Figs. 3-4 and the phase maps
  granflow plot segregation RUN.nc -o seg.png                     species heights and segregation index

A figure is written to its -o path (.png added if it has no extension; another extension
matplotlib knows, such as .pdf or .svg, chooses that format). A file of the wrong kind, or one
without the results a figure needs, is a one-line error saying what it is or lacks.
"""


def add_arguments(parser):
    figures = parser.add_subparsers(dest="figure", required=True, metavar="FIGURE")
    flux = figures.add_parser("flux", help="Fig. 1: heat flux against base frequency (log axis), with error bars")
    flux.add_argument("inputs", nargs="+", metavar="SUMMARY.nc", help="summary.nc of one or more sweeps")
    low = figures.add_parser("low-frequency", help="the low-frequency study: q(f) / q(reference) per estimator and "
                             "variant with error bars, and the extended type II fraction; prints the numbers")
    low.add_argument("inputs", nargs="+", metavar="SUMMARY.nc", help="summary.nc of one or more sweeps (with the "
                     "flux_estimators and collision_typing diagnostics)")
    low.add_argument("--estimator", action="append", metavar="NAME", dest="estimators",
                     help="a summary column to draw, e.g. net_heat_flux, collision_heat_flux, mean_heat_flux "
                     "(repeat for several; default: gross_heat_flux)")
    low.add_argument("--reference", type=float, default=100.0, help="reference frequency, Hz (default: %(default)s)")
    protocol = figures.add_parser("protocol", help="the low-frequency study's protocols: q(f) / q(reference) per "
                                  "measurement window cut from each point's per-interval series; prints the numbers")
    protocol.add_argument("inputs", nargs=1, metavar="SUMMARY.nc", help="summary.nc of a sweep measured from the start "
                          "(configs/studies/low_frequency/h5_protocol.yaml), its points' run files next to it")
    protocol.add_argument("--estimator", default="gross_heat_flux", choices=("gross_heat_flux", "net_heat_flux"),
                          help="the flux cut into windows (default: %(default)s)")
    protocol.add_argument("--reference", type=float, default=100.0, help="reference frequency, Hz (default: "
                          "%(default)s)")
    trajectories = figures.add_parser("trajectories", help="Fig. 5: grain and base heights over a few base periods")
    trajectories.add_argument("inputs", nargs=1, metavar="RUN.nc",
                              help="netCDF file of a run (with collision_typing, its interactions are marked)")
    trajectories.add_argument("--cycles", type=float, default=3.0, help="base periods shown (default: %(default)s)")
    trajectories.add_argument("--start", type=float, default=None,
                              help="first time shown, s (default: the first frame)")
    trajectories.add_argument("--replica", type=int, default=0,
                              help="the replica whose grains are shown, of a run of several (default: %(default)s)")
    laws = figures.add_parser("contact-laws", help="flux, granular temperature and collision types per variant")
    laws.add_argument("inputs", nargs=1, metavar="SUMMARY.nc", help="summary.nc of a sweep with variants")
    models = figures.add_parser("contact-models", help="flux and dissipation by pair type and mechanism (normal, "
                                "tangential, rolling) per variant")
    models.add_argument("inputs", nargs=1, metavar="SUMMARY.nc", help="summary.nc of a sweep with variants (the "
                        "points' run files next to it)")
    single = figures.add_parser("single-particle", help="the single-particle figures: trajectories, e_a against "
                                "v/v_b, phase maps")
    single.add_argument("inputs", nargs=1, metavar="SP.nc", help="netCDF file of granflow single-particle")
    segregation = figures.add_parser("segregation", help="each species' centre-of-mass height and the segregation "
                                     "index against time (the segregation diagnostic)")
    segregation.add_argument("inputs", nargs=1, metavar="RUN.nc", help="netCDF file of a run with the segregation "
                             "diagnostic")
    for sub in (flux, low, protocol, trajectories, laws, models, segregation):
        sub.add_argument("-o", "--output", required=True, metavar="OUT.png", help="figure file to write")
    single.add_argument("-o", "--output", required=True, metavar="DIR", help="folder for the PNG files")


def main(args):
    from pathlib import Path

    from granflow.errors import InputError

    for path in args.inputs:
        if not Path(path).is_file():
            raise InputError(f"{path}: no such file")
    try:
        from granflow.analysis import plots
    except ImportError:
        raise InputError("granflow plot needs matplotlib: pip install 'granflow[plot]'") from None
    if args.figure == "flux":
        written = [plots.plot_flux(args.inputs, args.output)]
    elif args.figure == "low-frequency":
        written = [_low_frequency(args)]
    elif args.figure == "protocol":
        written = [_protocol(args)]
    elif args.figure == "trajectories":
        from granflow.analysis.trajectories_plot import plot_trajectories

        written = [plot_trajectories(args.inputs[0], args.output, cycles=args.cycles, start=args.start,
                                     replica=args.replica)]
    elif args.figure == "contact-laws":
        written = [plots.plot_contact_laws(args.inputs[0], args.output)]
    elif args.figure == "contact-models":
        written = [plots.plot_contact_models(args.inputs[0], args.output)]
    elif args.figure == "segregation":
        from granflow.analysis.segregation_plot import plot_segregation

        written = [plot_segregation(args.inputs[0], args.output)]
    else:
        written = plots.plot_single_particle(args.inputs[0], args.output)
    for path in written:
        print(f"wrote {path}")
    return 0


def _low_frequency(args):
    """Draw the low-frequency figure and print its numbers as a Markdown table."""
    from granflow.analysis import low_frequency_plot as low

    estimators = tuple(args.estimators or low.DEFAULT_ESTIMATORS)
    written = low.plot_low_frequency(args.inputs, args.output, estimators, args.reference)
    print("\n".join(low.markdown_table(*low.ratio_rows(args.inputs, estimators, args.reference))))
    return written


def _protocol(args):
    """Draw the protocol figure and print its numbers as a Markdown table."""
    from granflow.analysis import low_frequency_plot as low

    written = low.plot_protocol(args.inputs[0], args.output, args.estimator, args.reference)
    print("\n".join(low.markdown_table(*low.protocol_rows(args.inputs[0], args.estimator, args.reference))))
    return written

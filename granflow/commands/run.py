"""Run a config: settle, measure, write a netCDF file and print the summary."""
import math

from granflow.commands.common import add_config_arguments, load_from_args


def add_arguments(parser):
    add_config_arguments(parser)
    parser.add_argument("-o", "--output", help="output file (default: output.path of the config)")
    parser.add_argument("--progress", action="store_true", default=None, help="show a progress bar (default: on a terminal)")
    parser.add_argument("--resume", action="store_true",
                        help="continue from the output's last checkpoint, appending to the same file")


def main(args):
    from granflow.errors import InputError
    from granflow.simulation import Simulation

    config = load_from_args(args)
    simulation = Simulation(config)
    output = args.output or config.output.path
    try:
        summary = simulation.run(output=output, progress=args.progress, resume=args.resume)
    except OSError as exc:  # the device filled up, or the file or its folder became unwritable, mid-run
        raise InputError(f"{output}: cannot write the output ({exc.strerror or exc})") from None
    if simulation.stepper.writes_output:  # one report from a run on several MPI ranks
        print(f"wrote {output}: {simulation.step_count} steps of dt = {simulation.dt:.4g} s ({simulation.backend})")
        for line in summary_lines(summary):
            print(f"  {line}")
    return 0


def summary_lines(summary):
    """The headline results of a run, as text lines ("n/a" for a value that is NaN, e.g. the
    flux shares and the energy balance of a run whose base does no work)."""
    lines = []
    if "mean_heat_flux" in summary:
        lines.append(f"mean heat flux = {_number(summary['mean_heat_flux'], '.5g')} ± "
                     f"{_number(summary['mean_heat_flux_stderr'], '.2g')} W m-2 "
                     f"({_count(summary['grain_base_collisions'])} grain-base contact episodes)")
    else:
        lines.append(f"mean base power per area = {_number(summary['mean_base_power_per_area'], '.5g')} W m-2")
    if "fraction_type_I" in summary:
        lines.append("collision types: " + ", ".join(
            f"{kind} {_number(summary[f'fraction_type_{kind}'], '.1%')} "
            f"(flux share {_number(summary[f'heat_flux_share_type_{kind}'], '.1%')})"
            for kind in ("I", "II", "extended_II")))
    no_base = not math.isfinite(summary.get("mean_base_power_per_area", 0.0))  # a cell without a base: area 0
    of_what = "the dissipated energy" if no_base else "the base work"
    lines.append(f"energy balance residual = {_number(summary['energy_balance_residual'], '.2e')} of {of_what}")
    return lines


def _number(value, spec):
    """``value`` formatted with ``spec``, or "n/a" if it is NaN."""
    value = float(value)
    return "n/a" if math.isnan(value) else format(value, spec)


def _count(value):
    """A count, or the mean of counts over replicas, as text: 272, 2.33."""
    value = float(value)
    return _number(value, ".0f" if value.is_integer() else ".2f")

"""Run a config: settle, measure, write a netCDF file and print the summary."""
from granflow.commands.common import add_config_arguments, load_from_args


def add_arguments(parser):
    add_config_arguments(parser)
    parser.add_argument("-o", "--output", help="output file (default: output.path of the config)")
    parser.add_argument("--progress", action="store_true", default=None, help="show a progress bar (default: on a terminal)")


def main(args):
    from granflow.simulation import Simulation

    config = load_from_args(args)
    simulation = Simulation(config)
    output = args.output or config.output.path
    summary = simulation.run(output=output, progress=args.progress)
    print(f"wrote {output}: {simulation.step_count} steps of dt = {simulation.dt:.4g} s ({simulation.backend})")
    for name in ("mean_heat_flux", "mean_base_power_per_area", "energy_balance_residual"):
        if name in summary:
            print(f"  {name} = {summary[name]:.6g}")
    return 0

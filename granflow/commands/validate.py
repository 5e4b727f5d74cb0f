"""Validate a config (and its overrides) and print it resolved, with calibrated dampings."""
import yaml

from granflow.commands.common import add_config_arguments, load_from_args


def add_arguments(parser):
    add_config_arguments(parser)


def main(args):
    from granflow.timestep import resolve_time_step

    config = load_from_args(args)
    print(yaml.safe_dump(config.to_dict(), sort_keys=False), end="")
    for pair, contact in config.contacts.items():
        if contact.calibrated:
            name = contact.law.damping_parameter
            print(f"# {pair}: {name} = {getattr(contact.law, name):.6g} calibrated for e = {contact.restitution} "
                  f"at {contact.reference_velocity} m/s")
    print(f"# dt = {resolve_time_step(config):.6g} s")
    print(f"# {args.config}: valid")
    return 0

"""Validate a config (and its overrides) and print it resolved, with calibrated dampings and each
species-pair override's law and sub-model types."""
import yaml

from granflow.commands.common import add_config_arguments, load_from_args


def add_arguments(parser):
    add_config_arguments(parser)


def main(args):
    from granflow.timestep import resolve_time_step

    config = load_from_args(args)
    print(yaml.safe_dump(config.to_dict(), sort_keys=False), end="")
    for pair, models in config.pair_models.items():
        _print_model(pair, models.default, [])
        for key, contact in models.overrides.items():
            submodels = [f"{kind} {model.name}" for kind, model in (("tangential", contact.friction.tangential),
                                                                    ("rolling", contact.friction.rolling)) if model]
            _print_model(f"{pair} ({key})", contact, [f"{contact.law.name} law", *submodels])
    print(f"# dt = {resolve_time_step(config):.6g} s")
    print(f"# {args.config}: valid")
    return 0


def _print_model(label, contact, words):
    """A comment line on one model: ``words``, then its calibrated damping (none: no line)."""
    if contact.calibrated:
        name = contact.law.damping_parameter
        words = [*words, f"{name} = {getattr(contact.law, name):.6g} calibrated for e = {contact.restitution} "
                         f"at {contact.reference_velocity} m/s"]
    if words:
        print(f"# {label}: {', '.join(words)}")

"""Arguments shared by the subcommands that read a config."""


def add_config_arguments(parser):
    parser.add_argument("config", help="YAML config file")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a config value, e.g. --set run.duration=0.1 (repeatable)")


def load_from_args(args):
    from granflow.config import load_config

    return load_config(args.config, args.overrides)

"""The ``granflow`` command line: run, validate, plugins, impact, single-particle, bench.

Exit codes: 0 success; 2 bad input (one line naming the key, file or value); 3 a run that went
numerically wrong (the output written so far is kept).
"""
import argparse
import sys
import warnings

from granflow.errors import InputError, NumericalError

COMMANDS = ("run", "validate", "plugins", "impact", "single-particle", "bench")
"""Subcommand modules in granflow.commands, each with ``add_arguments(parser)`` and ``main(args)``."""


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors raised as InputError (one line, exit code 2)."""

    def error(self, message):
        raise InputError(f"{message} (see `{self.prog} --help`)")


def build_parser():
    import importlib

    parser = _Parser(prog="granflow", description="DEM of vibrated granular beds")
    from granflow import __version__

    parser.add_argument("--version", action="version", version=f"granflow {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        module = importlib.import_module(f"granflow.commands.{name.replace('-', '_')}")
        command = sub.add_parser(name, help=module.__doc__.splitlines()[0], description=module.__doc__)
        module.add_arguments(command)
        command.set_defaults(handler=module.main)
    return parser


def main(argv=None):
    """Entry point of the console script; returns the exit code."""
    warnings.showwarning = _one_line_warning
    try:
        args = build_parser().parse_args(argv)
        return args.handler(args) or 0
    except InputError as exc:
        print(f"granflow: error: {exc}", file=sys.stderr)
        return 2
    except NumericalError as exc:
        print(f"granflow: stopped: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("granflow: interrupted", file=sys.stderr)
        return 130


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    print(f"granflow: warning: {message}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())

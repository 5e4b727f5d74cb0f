"""The ``granflow`` command line: one subcommand per module of ``granflow.commands`` (``COMMANDS``).

Exit codes: 0 success; 2 bad input (one line naming the key, file or value); 3 a run that went
numerically wrong (the output written so far is kept); 130 interrupted; 141 the reader of the
output closed the pipe (nothing printed).
"""
import argparse
import os
import sys
import warnings

from granflow.errors import InputError, NumericalError

COMMANDS = {
    "run": "run a config: settle, measure, write a netCDF file and print the summary",
    "validate": "validate a config and print it resolved, with calibrated dampings",
    "plugins": "list every registered component by kind, with the package it came from",
    "impact": "integrate one binary impact: restitution, contact time, maximum overlap",
    "single-particle": "the single-particle analysis (paper eq. 2-6): sweeps, trajectories, phase maps",
    "sweep": "run a parameter sweep: one run and netCDF file per point, summary netCDF and CSV",
    "plot": "draw the figures (flux against frequency, trajectories, contact laws, single-particle) as PNG",
    "bench": "time the step loop: us per step for the paper's bed and wider beds",
    "export": "export a run's frames for OVITO (extended XYZ) or ParaView (VTK .vtp + .pvd)",
    "animate": "render a side view of a run as a video (.mp4) or animated .gif",
}
"""Subcommands and their one-line help. Each is a module in granflow.commands with
``add_arguments(parser)`` and ``main(args)``; only the one being run is imported."""


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors raised as InputError (one line, exit code 2)."""

    def error(self, message):
        raise InputError(f"{message} (see `{self.prog} --help`)")


def build_parser(wanted=None):
    """The argument parser; with ``wanted`` (a command name), only that command's module is
    imported and given its arguments (the others are listed with their help)."""
    import importlib

    from granflow import __version__

    parser = _Parser(prog="granflow", description="DEM of vibrated granular beds")
    parser.add_argument("--version", action="version", version=f"granflow {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, help_text in COMMANDS.items():
        command = sub.add_parser(name, help=help_text, description=help_text)
        if wanted in (None, name):
            module = importlib.import_module(f"granflow.commands.{name.replace('-', '_')}")
            module.add_arguments(command)
            command.set_defaults(handler=module.main)
    return parser


def main(argv=None):
    """Entry point of the console script; returns the exit code."""
    warnings.showwarning = _one_line_warning
    try:
        argv = sys.argv[1:] if argv is None else list(argv)
        wanted = next((arg for arg in argv if not arg.startswith("-")), None)
        args = build_parser(wanted if wanted in COMMANDS else None).parse_args(argv)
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
    except BrokenPipeError:  # the reader closed the pipe (`granflow validate ... | head`): end quietly, as Unix tools
        return closed_pipe_status()


def closed_pipe_status():
    """After a ``BrokenPipeError`` on stdout: send what is left of stdout to /dev/null (so that
    the interpreter's final flush does not fail again) and return 141 (128 + SIGPIPE), the
    status of a Unix tool whose pipe was closed."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return 141


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    print(f"granflow: warning: {message}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())

"""The ``mrrsim`` command line: one unit per command (:class:`Command`, its arguments and its
action side by side), listed in :data:`COMMANDS`; :mod:`mrrsim.cli.errors` maps each exception to
its exit code and one-line message.

Adding a command: a :class:`Command` subclass in the module of its theme (or a new one), and its
class in :data:`COMMANDS` where ``mrrsim --help`` should list it.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Sequence

from mrrsim import __version__
from mrrsim.cli.analysis import Robustness, Stability
from mrrsim.cli.base import Command, error, warn
from mrrsim.cli.errors import failure_for, message
from mrrsim.cli.experiment import Run
from mrrsim.cli.export_c import ExportC
from mrrsim.cli.fuzzy import ExportFis, Fis, FuzzyDemo
from mrrsim.cli.jobs import Calibrate, Sweep, Tune
from mrrsim.cli.readers import Compare, Plot, Recover, View, web_viewer
from mrrsim.cli.robot import Identify, Model
from mrrsim.cli.validate import Validate

__all__ = ["COMMANDS", "Command", "build_parser", "main", "web_viewer"]

#: Every command, in the order ``mrrsim --help`` lists them.
COMMANDS: tuple[type[Command], ...] = (
    FuzzyDemo,
    Fis,
    ExportFis,
    ExportC,
    Identify,
    Model,
    Run,
    Validate,
    Stability,
    Robustness,
    Sweep,
    Tune,
    Calibrate,
    View,
    Plot,
    Recover,
    Compare,
)

DESCRIPTION = "The ``mrrsim`` command line."


def build_parser() -> argparse.ArgumentParser:
    """The argument parser: one subparser per command of :data:`COMMANDS`, whose instance it
    holds as ``args.unit``."""
    parser = argparse.ArgumentParser(prog="mrrsim", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"mrrsim {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    for kind in COMMANDS:
        unit = kind()
        sub = commands.add_parser(unit.name, help=unit.help)
        unit.add_arguments(sub)
        sub.set_defaults(unit=unit)
    return parser


def _entry_points() -> None:
    """Load the installed plugins' entry points; one that fails is a warning line, not an error."""
    import warnings

    from mrrsim.plugins import PluginWarning, load_entry_points

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PluginWarning)
        load_entry_points()
    for w in caught:
        if issubclass(w.category, PluginWarning):
            warn(str(w.message))
        else:
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)


@contextlib.contextmanager
def _warnings_as_lines():
    """mrrsim's own warnings (a category defined in mrrsim) shown as ``warning: text`` lines, each
    once; any other as Python shows it."""
    import warnings

    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if category.__module__.startswith("mrrsim."):
            warn(str(message))
        else:
            shown(message, category, filename, lineno, file, line)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``mrrsim ARGV``; its exit code. A command's failure (:mod:`mrrsim.cli.errors`) is one
    line on stderr and its exit code.

    Parameters
    ----------
    argv
        The arguments (default: the process's).
    """
    _entry_points()
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    unit: Command = args.unit
    try:
        with _warnings_as_lines():
            return unit.run(args)
    except BaseException as err:
        failure = failure_for(err, unit.failures)
        if failure is None:
            raise
        error(unit.name, message(failure, err, unit.kept))
        return failure.code


if __name__ == "__main__":
    sys.exit(main())

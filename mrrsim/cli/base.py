"""A command of the ``mrrsim`` command line as one unit, and the options several commands share.

A command is a :class:`Command` subclass: its name, its help line, its arguments
(:meth:`Command.add_arguments`) and its action (:meth:`Command.run`) side by side, and the policy
of :mod:`mrrsim.cli.errors` that turns its exceptions into exit codes. :data:`mrrsim.cli.COMMANDS`
lists them, in the order ``mrrsim --help`` shows them (after ``optuna/cli.py``'s ``_COMMANDS``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from typing import ClassVar

from mrrsim.cli.errors import BAD_INPUT, Failure


class Command:
    """One ``mrrsim`` subcommand.

    Subclasses set :attr:`name` and :attr:`help`, add their arguments in :meth:`add_arguments`
    and act in :meth:`run`, which returns the exit code. An exception that :attr:`failures` holds
    becomes ``mrrsim NAME: message`` on stderr and that failure's exit code.
    """

    name: ClassVar[str]
    """The command's name, as typed (``export-fis``)."""
    help: ClassVar[str]
    """Its line in ``mrrsim --help``."""
    failures: ClassVar[Mapping[str, Failure]] = BAD_INPUT
    """Which exceptions are the user's (:mod:`mrrsim.cli.errors`), with their exit codes."""
    kept: ClassVar[str] = ""
    """For a resumable job: what a stopped run keeps, said when it stops."""

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        """Add the command's arguments to its parser.

        Parameters
        ----------
        parser
            The command's own subparser.
        """

    def run(self, args: argparse.Namespace) -> int:
        """Carry out the command; its exit code.

        Parameters
        ----------
        args
            The parsed arguments.
        """
        raise NotImplementedError


def warn(text: str) -> None:
    """Print ``warning: text`` on stderr."""
    print(f"warning: {text}", file=sys.stderr)


def error(command: str, text: str) -> None:
    """Print ``mrrsim COMMAND: text`` on stderr."""
    print(f"mrrsim {command}: {text}", file=sys.stderr)


def names(text: str) -> list[str]:
    """``NAME,…`` as a list (argparse type)."""
    found = [n.strip() for n in text.split(",") if n.strip()]
    if not found:
        raise argparse.ArgumentTypeError("expected NAME,… (at least one name)")
    return found


def positive_int(text: str) -> int:
    """An integer ≥ 1 (argparse type)."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def controllers_option(parser: argparse.ArgumentParser, text: str) -> None:
    """``--controllers NAME,…``."""
    parser.add_argument("--controllers", type=names, metavar="NAME,…", help=text)


def plugins_option(parser: argparse.ArgumentParser) -> None:
    """``--plugin MODULE`` (repeatable)."""
    parser.add_argument(
        "--plugin",
        action="append",
        default=[],
        metavar="MODULE",
        help="load a plugin first: a module name or a .py file that registers controller types, sinks, engines, "
        "robot modules or stability cases (repeatable; saved with the config, so a resume needs no flag)",
    )


def overrides_option(parser: argparse.ArgumentParser, what: str = "config") -> None:
    """``--set KEY=VALUE`` (repeatable) and ``--plugin``."""
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE", help=f"override a {what} key (repeatable)"
    )
    plugins_option(parser)


def load_experiment(args: argparse.Namespace):
    """The experiment config of ``args`` (with --set, --plugin, --robots, --controllers); a note
    when the chosen controllers leave out the baseline, which runs too."""
    from mrrsim.config import load_experiment as load

    chosen = getattr(args, "controllers", None) or []
    config = load(args.config, args.set, args.plugin, getattr(args, "robots", None) or [], chosen)
    if chosen and config.baseline not in chosen:
        print(f"note: {config.baseline} runs too, as the baseline that PIm is measured against", file=sys.stderr)
    return config

"""Which exception a command turns into which exit code and one-line message: the one table.

A command names one of the policies below (:attr:`mrrsim.cli.base.Command.failures`); the entry
point looks the exception up along its class's MRO, so the most specific entry wins
(``OutputError`` before ``OSError``). An exception no entry holds is a bug: its traceback shows.

Exception types are named ``"module:Class"`` and looked up only in modules already imported (an
instance of a class whose module was never imported cannot exist), so that ``--help`` imports
none of the layers.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping
from typing import NamedTuple


class Failure(NamedTuple):
    """An exit code and the message after ``mrrsim COMMAND: `` (``{err}``: the exception's text,
    ``{kept}``: what a resumable job keeps), or a function of the exception giving it."""

    code: int
    message: str | Callable[[BaseException], str]


def _output_remedy(err: BaseException) -> str:
    remedy = (
        "free some space, pass another --logs, or record less (--set record.sinks=[mcap], --no-record)"
        if getattr(err, "no_room", False)
        else "pass a writable directory as --logs"
    )
    return f"{err}; nothing ran ({remedy})"


CONFIG_ERROR = "mrrsim.config.loading:ConfigError"
OUTPUT_ERROR = "mrrsim.record.files:OutputError"

#: Bad input of any kind: every mrrsim error for it (ConfigError, LogError, FuzzyFileError,
#: CoverageError, ExportError, RobotBuildError) is a ValueError.
BAD_INPUT: Mapping[str, Failure] = {"builtins:ValueError": Failure(2, "{err}")}
#: Bad input, or a file that cannot be read or written.
FILES: Mapping[str, Failure] = {**BAD_INPUT, "builtins:OSError": Failure(2, "{err}")}
#: A two-run comparison: a run directory without its results, or results without a key.
RESULTS: Mapping[str, Failure] = {**FILES, "builtins:KeyError": Failure(2, "{err}")}
#: Repairing files in place: an unreadable one fails the command (1), not its input.
REPAIR: Mapping[str, Failure] = {"builtins:ValueError": Failure(1, "{err}"), "builtins:OSError": Failure(1, "{err}")}
#: An experiment run: a bad config, or an output directory it cannot write before anything ran.
RUN: Mapping[str, Failure] = {CONFIG_ERROR: Failure(2, "{err}"), OUTPUT_ERROR: Failure(2, _output_remedy)}
#: A resumable job (a sweep, a study): bad input or an unwritable output (2), a write that failed
#: mid-job, as on a full disk (3), or Ctrl-C (130), each saying what is kept.
JOB: Mapping[str, Failure] = {
    **BAD_INPUT,
    OUTPUT_ERROR: Failure(2, "{err}"),
    "builtins:OSError": Failure(3, "stopped: {err}; {kept}: make room and run it again to resume"),
    "builtins:KeyboardInterrupt": Failure(130, "interrupted; {kept}, run it again to resume"),
}


def _loaded(name: str) -> type | None:
    module, _, attribute = name.partition(":")
    return getattr(sys.modules.get(module), attribute, None)


def failure_for(err: BaseException, policy: Mapping[str, Failure]) -> Failure | None:
    """The policy's entry for ``err``'s most specific class, or None (the exception propagates)."""
    entries = {cls: failure for name, failure in policy.items() if (cls := _loaded(name)) is not None}
    for cls in type(err).__mro__:
        if cls in entries:
            return entries[cls]
    return None


def message(failure: Failure, err: BaseException, kept: str) -> str:
    """The failure's one-line message for ``err``."""
    text = failure.message
    return text(err) if callable(text) else text.format(err=err, kept=kept)

"""The command line as units (mrrsim.cli): one table of commands, one table of failures, and the
``--help`` texts and exit codes of the command line before it was split (tests/data/cli_help.json,
written by the old mrrsim/cli.py at COLUMNS=100)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from mrrsim.cli import COMMANDS, Command, main
from mrrsim.cli.errors import BAD_INPUT, FILES, JOB, REPAIR, RUN, failure_for, message
from mrrsim.config import ConfigError
from mrrsim.record.files import OutputError

GOLDEN = Path(__file__).parents[1] / "data" / "cli_help.json"

#: Prints every command's --help as JSON, in a fresh interpreter (no test plugin's engine loaded).
_DUMP = """
import contextlib, io, json
from mrrsim.cli import build_parser
parser, out = build_parser(), {}
for name in ["mrrsim", *parser._subparsers._group_actions[0].choices]:
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer), contextlib.suppress(SystemExit):
        parser.parse_args(["--help"] if name == "mrrsim" else [name, "--help"])
    out[name] = buffer.getvalue()
print(json.dumps(out))
"""


def test_every_help_text_is_the_one_before_the_split():
    """Every command's --help, byte for byte, in a fresh interpreter. The golden file was written by
    Python 3.11's argparse, which CI and the README's machine run; another minor version formats
    help otherwise (3.13 wraps and joins metavars differently), so the test is 3.11's."""
    if sys.version_info[:2] != (3, 11):
        pytest.skip(f"the help texts were written by Python 3.11's argparse; this is {sys.version.split()[0]}")
    env = {**os.environ, "COLUMNS": "100"}
    done = subprocess.run([sys.executable, "-P", "-c", _DUMP], capture_output=True, text=True, env=env, check=True)
    now, before = json.loads(done.stdout), json.loads(GOLDEN.read_text())
    assert list(now) == list(before)  # the same commands, in the same order
    for name, text in before.items():
        assert now[name] == text, name


def test_the_table_lists_each_command_once_with_its_arguments_and_action_side_by_side():
    names = [c.name for c in COMMANDS]
    assert len(names) == len(set(names)) == 17
    for command in COMMANDS:
        assert command.help and command.run is not Command.run, command.name


@pytest.mark.parametrize(
    ("policy", "err", "code", "text"),
    [
        (BAD_INPUT, ConfigError("bad key"), 2, "bad key"),
        (BAD_INPUT, OSError("disk"), None, None),  # not the user's: the traceback shows
        (FILES, FileNotFoundError("no such file"), 2, "no such file"),
        (REPAIR, ValueError("torn"), 1, "torn"),
        (RUN, OutputError("cannot write logs", False), 2, "cannot write logs; nothing ran (pass a writable directory as --logs)"),
        (RUN, ValueError("a bug"), None, None),
        (JOB, OutputError("cannot write out", True), 2, "cannot write out"),  # the most specific class first
        (JOB, OSError("No space left"), 3, "stopped: No space left; KEPT: make room and run it again to resume"),
        (JOB, KeyboardInterrupt(), 130, "interrupted; KEPT, run it again to resume"),
        (JOB, RuntimeError("a bug"), None, None),
    ],
)  # fmt: skip
def test_each_exception_maps_to_its_exit_code_and_line(policy, err, code, text):
    failure = failure_for(err, policy)
    assert (failure and failure.code) == code
    if failure is not None:
        assert message(failure, err, "KEPT") == text


def test_a_failure_is_one_line_and_its_code(tmp_path, capsys):
    """Through main: an unreadable config (2), a job given --workers and --scheduler (2), a run
    directory that is no directory (2)."""
    assert main(["run", str(tmp_path / "missing.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mrrsim run: ") and err.count("\n") == 1 and "Traceback" not in err
    assert main(["sweep", "x.yaml", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert capsys.readouterr().err == "mrrsim sweep: give --workers or --scheduler, not both\n"
    assert main(["recover", str(tmp_path / "nothing")]) == 2
    assert capsys.readouterr().err == f"mrrsim recover: {tmp_path / 'nothing'} is not a directory\n"


def test_export_c_without_inputs_names_no_file_it_did_not_write(tmp_path, capsys):
    """Without --inputs no inputs.csv is written, and the printed line says what the harness reads
    and how to make that file, instead of feeding it the missing file."""
    from mrrsim.resources import configs_dir

    out = tmp_path / "c"
    args = ["export-c", str(configs_dir() / "paper_handtuned.yaml"), "--controller", "IT2 varying", "--robot", "parallel"]
    assert main([*args, "--out", str(out), "--set", "sensor.rate={kind: lowpass, cutoff_hz: 10.0}"]) == 0
    printed = capsys.readouterr().out
    assert not (out / "inputs.csv").exists()
    assert "inputs.csv" not in printed.replace(f"as {out}/inputs.csv", "") and "--inputs RECORDING" in printed

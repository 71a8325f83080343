"""The README's test command on a bare machine: the tests that need a Debian package (chromium,
fuzzylite and its examples, cc/gcc, make, gcc-arm-none-eabi) skip there, naming it, instead of
failing; and ``CI`` is read as a boolean.

Skips happen when tests run, not at collection, so the tool-dependent test files themselves run
here in a subprocess with those tools taken off ``PATH``, ``CI`` unset and the fuzzylite examples'
folder (``MRRSIM_FUZZYLITE_EXAMPLES``) pointed at an empty one.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from required_tools import in_ci, missing

ROOT = Path(__file__).resolve().parents[2]
#: The programs of the Debian packages the tests use (gcc's and the cross-compiler's by prefix).
HIDDEN = ("chromium", "fuzzylite", "cc", "c89", "c99", "make", "gcc", "x86_64-linux-gnu-gcc", "arm-none-eabi-")
#: The test files that use those packages, and the one test of a file that needs chromium alone
#: (the rest of test_docs_site.py builds the site, which needs none of them).
FILES = [
    "tests/fuzzy/test_fis.py",
    "tests/fuzzy/test_fml.py",
    "tests/control/test_export_c.py",
    "tests/system/test_browser.py",
    "tests/system/test_lichtblick.py",
    "tests/system/test_docs_site.py::test_the_home_page_and_a_gallery_page_render_in_chromium",
]
#: What a skip must name: each package's program (``no cc (apt-get install gcc; …)``).
NAMED = ("no chromium", "no fuzzylite", "no cc", "no make", "no arm-none-eabi-gcc", "no Lichtblick build")


def _hidden(name: str) -> bool:
    return name in HIDDEN or name.startswith(("gcc", "arm-none-eabi-", "chromium", "x86_64-linux-gnu-gcc"))


def bare_path(folder: Path) -> str:
    """A ``PATH`` of one folder holding a link to every program on today's ``PATH`` (this
    interpreter's first) but the hidden ones."""
    folder.mkdir()
    for directory in [str(Path(sys.executable).parent), *os.environ.get("PATH", "").split(os.pathsep)]:
        if not os.path.isdir(directory):
            continue
        for entry in os.scandir(directory):
            target = folder / entry.name
            if not _hidden(entry.name) and not target.exists() and os.access(entry.path, os.X_OK):
                target.symlink_to(entry.path)
    return str(folder)


def run_files(tmp_path: Path, files: list[str], env: dict[str, str]) -> dict[str, tuple[str, str]]:
    """Run test files in a pytest subprocess: each test's outcome (passed, skipped, failed) and message."""
    report = tmp_path / "report.xml"
    # -P: not the checkout's sources ahead of the installed mrrsim (python -m puts the cwd first)
    command = [sys.executable, "-P", "-m", "pytest", *files, "-n", "0", "-q", "-p", "no:cacheprovider"]
    done = subprocess.run(command + [f"--junitxml={report}"], cwd=ROOT, env=env, capture_output=True, text=True)
    assert report.is_file(), done.stdout[-3000:] + done.stderr[-3000:]
    outcomes = {}
    for case in ET.parse(report).getroot().iter("testcase"):
        name = f"{case.get('classname')}::{case.get('name')}"
        outcome, message = "passed", ""
        for child in case:
            if child.tag in ("failure", "error", "skipped"):
                outcome, message = child.tag, f"{child.get('message', '')} {child.text or ''}"
        outcomes[name] = (outcome, message)
    return outcomes


def _environment(path: str, examples: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("CI", "MRRSIM_CHROMIUM", "PYTEST_ADDOPTS")}
    env.update(PATH=path, MRRSIM_FUZZYLITE_EXAMPLES=str(examples))
    env.pop("PYTEST_XDIST_WORKER", None)
    return env


@pytest.mark.slow
def test_the_tool_dependent_tests_skip_naming_their_tool_on_a_bare_machine(tmp_path):
    """No test fails; every skip names its tool; and each tool's tests do skip (so the selection
    holds the tests it is meant to hold)."""
    examples = tmp_path / "no-examples"
    examples.mkdir()
    outcomes = run_files(tmp_path, FILES, _environment(bare_path(tmp_path / "bin"), examples))
    assert len(outcomes) >= 40, sorted(outcomes)
    failed = {name: message[:600] for name, (outcome, message) in outcomes.items() if outcome in ("failure", "error")}
    assert not failed, failed
    skips = {name: message for name, (outcome, message) in outcomes.items() if outcome == "skipped"}
    unnamed = {name: message for name, message in skips.items() if not any(n in message for n in NAMED)}
    assert not unnamed, unnamed
    for tool in ("no chromium", "no fuzzylite", "no cc", "no arm-none-eabi-gcc"):
        assert any(tool in message for message in skips.values()), f"no test skipped for {tool}"
    assert any("test_fuzzylite_s_shipped" in name for name in skips)
    assert any("test_pyit2fls" in name or "pyit2fls" in name for name in outcomes)


def test_fuzzylite_s_examples_are_looked_for_where_the_setting_says(tmp_path):
    """With fuzzylite on PATH but its examples' folder empty, the shipped-examples test skips
    naming the folder (checked where fuzzylite is installed: in CI it is, by .ci/run)."""
    if shutil.which("fuzzylite") is None:
        missing("fuzzylite's examples setting", ["no fuzzylite (apt-get install fuzzylite; .ci/run installs it)"])
    examples = tmp_path / "no-examples"
    examples.mkdir()
    files = ["tests/fuzzy/test_fis.py::test_fuzzylite_s_shipped_sugeno_examples_evaluate_as_fuzzylite_evaluates_them"]
    outcomes = run_files(tmp_path, files, _environment(os.environ["PATH"], examples))
    assert len(outcomes) == 3
    for outcome, message in outcomes.values():
        assert outcome == "skipped" and f"no fuzzylite examples at {examples}" in message, message


@pytest.mark.parametrize(
    ("value", "expected"),
    [("", False), ("0", False), ("false", False), ("False", False), ("no", False), ("off", False),
     ("true", True), ("1", True), ("yes", True), ("woodpecker", True)],
)  # fmt: skip
def test_ci_is_read_as_a_boolean(monkeypatch, value, expected):
    """``CI=false`` is not CI: a missing tool skips there, as without ``CI``; ``CI=true`` fails."""
    monkeypatch.setenv("CI", value)
    assert in_ci() is expected
    with pytest.raises(pytest.fail.Exception if expected else pytest.skip.Exception, match="a tool: no x"):
        missing("a tool", ["no x"])

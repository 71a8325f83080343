"""Outside programs the tests hold mrrsim to (chromium, fuzzylite and its examples, cc, make,
arm-none-eabi-gcc, pyit2fls): a test that needs a missing one skips outside CI and fails in CI
(``CI`` true, as ``.ci/run`` sets it, which installs them).

Each test looks for its tool before it touches any file of the tool's package, so that on a bare
machine it skips with the tool's name rather than failing on a missing file
(tests/system/test_bare_machine.py runs these tests with the tools hidden and holds them to that).
"""

from __future__ import annotations

import importlib
import os
import shutil
from pathlib import Path

import pytest

#: ``CI``'s values that mean "not CI" (case folded); any other non-empty value is CI, as CI
#: services set it (``true``, ``1``, or the service's name).
_NOT_CI = {"", "0", "false", "no", "off"}

#: Debian's fuzzylite examples, unless ``MRRSIM_FUZZYLITE_EXAMPLES`` names another folder.
FUZZYLITE_EXAMPLES = Path("/usr/share/doc/fuzzylite/examples")


def in_ci() -> bool:
    """Whether the tests run in CI: ``CI`` read as a boolean (``CI=false`` and ``CI=0`` are not CI)."""
    return os.environ.get("CI", "").strip().lower() not in _NOT_CI


def missing(what: str, reasons: list[str]) -> None:
    """Skip (outside CI) or fail (in CI) the test, saying what is missing."""
    if reasons:
        (pytest.fail if in_ci() else pytest.skip)(f"{what}: " + "; ".join(reasons))


def tool(command: str, package: str, what: str) -> str:
    """The path of ``command``, or the test skipped (failed in CI) naming the Debian ``package``."""
    path = shutil.which(command)
    missing(what, [] if path else [f"no {command} (apt-get install {package}; .ci/run installs it)"])
    return path


def fuzzylite_examples(folder: str) -> Path:
    """A folder of fuzzylite's shipped examples (e.g. ``takagi-sugeno/octave``), once the fuzzylite
    command is known to be there; skipped (failed in CI) where either is missing."""
    tool("fuzzylite", "fuzzylite", "fuzzylite's examples")
    path = Path(os.environ.get("MRRSIM_FUZZYLITE_EXAMPLES") or FUZZYLITE_EXAMPLES) / folder
    missing("fuzzylite's examples", [] if path.is_dir() else [f"no fuzzylite examples at {path} (apt-get install fuzzylite)"])
    return path


def module(name: str, extra: str = "test"):
    """The Python package ``name`` (an independent oracle, such as pyit2fls), or the test skipped
    (failed in CI) naming the extra that installs it."""
    try:
        return importlib.import_module(name)
    except ImportError as err:
        missing(f"the {name} oracle", [f"no {name} ({err}; pip install '.[{extra}]')"])

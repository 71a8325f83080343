"""The console script, run as a user runs it."""

from __future__ import annotations

import subprocess
import sys

import mrrsim


def _run(*args):
    return subprocess.run([sys.executable, "-m", "mrrsim.cli", *args], capture_output=True, text=True, check=False)


def test_version_and_help():
    """`mrrsim --version` prints the package version and `--help` lists the commands."""
    out = _run("--version")
    assert out.returncode == 0 and out.stdout.strip() == f"mrrsim {mrrsim.__version__}"
    out = _run("--help")
    assert out.returncode == 0 and "fuzzy-demo" in out.stdout


def test_fuzzy_demo_prints_table_4_1_corners_for_t1():
    """The T1 surface at the grid corners is Table 4.1's (e, ė) = (NB, NB) -> NB ... entries."""
    out = _run("fuzzy-demo", "--engine", "t1", "--points", "3")
    assert out.returncode == 0, out.stderr
    rows = [line.split() for line in out.stdout.splitlines()[-3:]]
    values = [[float(v) for v in r[1:]] for r in rows]
    assert values == [[-1.0, -1.0, 0.0], [-1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]


def test_fuzzy_demo_rejects_bad_arguments():
    """Bad arguments exit non-zero with a message naming the argument."""
    out = _run("fuzzy-demo", "--points", "1")
    assert out.returncode != 0 and "--points" in out.stderr
    out = _run("fuzzy-demo", "--engine", "nope")
    assert out.returncode != 0 and "invalid choice" in out.stderr

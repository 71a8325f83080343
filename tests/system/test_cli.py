"""The console script, run as a user runs it."""

from __future__ import annotations

import mrrsim


def test_version_and_help(mrrsim_cli):
    """`mrrsim --version` prints the package version and `--help` lists the commands."""
    out = mrrsim_cli("--version")
    assert out.returncode == 0 and out.stdout.strip() == f"mrrsim {mrrsim.__version__}"
    out = mrrsim_cli("--help")
    assert out.returncode == 0 and "fuzzy-demo" in out.stdout


def test_fuzzy_demo_prints_table_4_1_corners_for_t1(mrrsim_cli):
    """The T1 surface at the grid corners is Table 4.1's (e, ė) = (NB, NB) -> NB ... entries."""
    out = mrrsim_cli("fuzzy-demo", "--engine", "t1", "--points", "3")
    assert out.returncode == 0, out.stderr
    rows = [line.split() for line in out.stdout.splitlines()[-3:]]
    values = [[float(v) for v in r[1:]] for r in rows]
    assert values == [[-1.0, -1.0, 0.0], [-1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]


def test_fuzzy_demo_rejects_bad_arguments(mrrsim_cli):
    """Bad arguments exit non-zero with a message naming the argument."""
    out = mrrsim_cli("fuzzy-demo", "--points", "1")
    assert out.returncode != 0 and "--points" in out.stderr
    out = mrrsim_cli("fuzzy-demo", "--engine", "nope")
    assert out.returncode != 0 and "invalid choice" in out.stderr

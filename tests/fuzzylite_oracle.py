"""Debian's fuzzylite 6.0 command line as the .fis tests' oracle, and the comparison with it.

fuzzylite imports a .fis and evaluates it on an FLD file of inputs with its own C++ engine; it
shares no code with mrrsim. The comparison helper writes mrrsim's system with mrrsim's writer
(the file is what is being tested both ways) and skips the inputs where fuzzylite's tolerance
drops a rule.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
from mrrsim.fuzzy.io import SugenoSystem, write_fis
from required_tools import tool


def fuzzylite() -> str:
    """fuzzylite's path; the test skips without it (fails in CI, where .ci/run installs it)."""
    return tool("fuzzylite", "fuzzylite", ".fis oracle")


def fuzzylite_outputs(fis: Path, x: np.ndarray, tmp: Path) -> np.ndarray:
    """fuzzylite's outputs at inputs x: it imports the .fis and evaluates it on an FLD file."""
    np.savetxt(tmp / "inputs.fld", x, fmt="%.17g")
    out = tmp / "outputs.fld"
    subprocess.run(
        [fuzzylite(), "-i", str(fis), "-if", "fis", "-o", str(out), "-of", "fld", "-d", str(tmp / "inputs.fld")]
        + ["-decimals", "17", "-dheader", "false", "-dinputs", "false"],
        check=True,
        capture_output=True,
    )
    return np.loadtxt(out)


def agrees_with_fuzzylite(fis: SugenoSystem, x: np.ndarray, tmp: Path, path: Path | None = None) -> None:
    """mrrsim's outputs equal fuzzylite's to 1e-9 wherever fuzzylite evaluates every firing rule.
    fuzzylite compares with a tolerance of 1e-6 (``fuzzylite::macheps``) and so skips a rule that
    fires at most that much; those inputs (a few in a hundred, for Gaussian sets) are left out, and
    there the outputs still agree to the skipped rules' share."""
    fuzzylite()  # before anything is written for it
    expected = fuzzylite_outputs(write_fis(fis, tmp / "oracle.fis") if path is None else path, x, tmp)
    f, _ = fis.fuzzy_system().rule_base.firing_interval(x)
    skipped = (f > 0) & (f < 1.000001e-6)
    kept = ~skipped.any(axis=-1)
    assert kept.mean() > 0.9
    y = fis.evaluate(x)
    np.testing.assert_allclose(y[kept], expected[kept], rtol=0, atol=1e-9)
    share = (f * skipped).sum(axis=-1) / f.sum(axis=-1)
    assert np.all(np.abs(y - expected) <= 1e-9 + 2 * share * np.abs(y).max())


def random_inputs(fis: SugenoSystem, count: int, seed: int) -> np.ndarray:
    low, high = (np.array([v.range[k] for v in fis.inputs]) for k in (0, 1))
    return low + (high - low) * np.random.default_rng(seed).random((count, len(fis.inputs)))

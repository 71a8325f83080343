"""CI regression: the short paper suite's MSE against the committed golden file."""

from __future__ import annotations

from pathlib import Path

import pytest

from mrrsim.experiment.regression import RTOL, current_mse, diff_table, differences, read_golden

GOLDEN = Path(__file__).parent / "golden" / "paper_short.json"


@pytest.mark.parametrize("kernels", ["numba", "numpy"])
def test_paper_suite_mse_matches_golden(kernels):
    """All ten runs of configs/paper.yaml over one period: each MSE (4.52) within RTOL of the golden
    file, on the compiled path (the default) and on the NumPy laws it is tested against."""
    rows = differences(current_mse(kernels), read_golden(GOLDEN))
    bad = [r for r in rows if not r[-1]]
    if bad:
        pytest.fail(
            f"MSE moved beyond rtol = {RTOL} (refresh on purpose with scripts/update_golden.py):\n" + diff_table(rows)
        )


def test_diff_table_flags_what_moved():
    """The failure report names the run, the joint and the change."""
    rows = differences({"parallel": {"PD": [1.0, 2.0]}}, {"parallel": {"PD": [1.0, 1.0], "IT2 fixed": [0.5, 0.5]}})
    table = diff_table(rows)
    assert "PD" in table and "+100.000%" in table and "missing" in table
    assert sum(not r[-1] for r in rows) == 3

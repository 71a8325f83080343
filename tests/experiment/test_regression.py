"""CI regression: the short paper suite's MSE against the committed golden file."""

from __future__ import annotations

from pathlib import Path

import pytest

from mrrsim.config import load_experiment
from mrrsim.experiment.regression import FLOOR, GOLDENS, current_mse, diff_table, differences, read_golden

from mrrsim.resources import configs_dir

DIRECTORY = Path(__file__).parent / "golden"
GOLDEN = DIRECTORY / "paper_short.json"
TUNING_KEYS = ["kp", "kd", "m", "n", "fuzzy_gain", "e_range_deg", "e_dot_range_deg_s", "adaptation_gain"]


def _moved(overrides: list[str]) -> list:
    golden, rtol = read_golden(GOLDEN)
    return [r for r in differences(current_mse(overrides), golden, rtol) if not r[-1]]


@pytest.mark.parametrize("name", list(GOLDENS))
def test_paper_suite_mse_matches_golden(name):
    """All ten runs of configs/paper.yaml over one period, with what configs/paper.yaml runs and
    with the former 10 Hz low-pass rate estimate (whose file is unchanged since it was the
    config's): each MSE (4.52) within its cell's measured tolerance (the golden file says how it
    was measured)."""
    golden, rtol = read_golden(DIRECTORY / name)
    rows = differences(current_mse(GOLDENS[name]), golden, rtol)
    if any(not r[-1] for r in rows):
        pytest.fail("MSE moved beyond its cell's tolerance (refresh on purpose with scripts/update_golden.py):\n"
                    + diff_table(rows))  # fmt: skip
    assert min(t for c in rtol.values() for v in c.values() for t in v) >= FLOOR


@pytest.mark.slow
@pytest.mark.parametrize("change", ["tuning.kd=15.1", *(f"{k}*1.005" for k in TUNING_KEYS), "fou_half_width*1.005"])
def test_a_small_change_of_one_tuning_key_moves_a_cell_past_its_tolerance(change):
    """Kd 15 → 15.1 (+0.67 %, which the former single 1 % tolerance let through), and each tuning key
    0.5 % up alone, move at least one cell past its tolerance."""
    if "*" in change:
        key = change.split("*")[0]
        value = getattr(load_experiment(configs_dir() / "paper.yaml").tuning, key)
        assert isinstance(value, float), f"tuning.{key} of the paper config is {value!r}, not one number"
        change = f"tuning.{key}={value * 1.005!r}"
    assert _moved([change]), f"{change} moved no cell past its tolerance"


def test_diff_table_flags_what_moved():
    """The failure report names the run, the joint and the change."""
    rtol = {"parallel": {"PD": [1e-4, 1e-4], "IT2 fixed": [1e-4, 1e-4]}}
    rows = differences(
        {"parallel": {"PD": [1.0, 2.0]}}, {"parallel": {"PD": [1.0, 1.0], "IT2 fixed": [0.5, 0.5]}}, rtol
    )
    table = diff_table(rows)
    assert "PD" in table and "+100.000%" in table and "missing" in table
    assert sum(not r[-1] for r in rows) == 3

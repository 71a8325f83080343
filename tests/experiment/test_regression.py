"""CI regression: the main job's and the hand-tuned suite's MSEs against the committed golden files."""

from __future__ import annotations

from pathlib import Path

import pytest

from mrrsim.config import load_experiment
from mrrsim.experiment.regression import GOLDENS, current_mse, diff_table, differences, read_golden

from mrrsim.resources import configs_dir

DIRECTORY = Path(__file__).parent / "golden"
TUNING_KEYS = ["kp", "kd", "m", "n", "fuzzy_gain", "e_range_deg", "e_dot_range_deg_s", "adaptation_gain", "fou_half_width"]


def _moved(name: str, overrides: list[str]) -> list:
    golden, rtol = read_golden(DIRECTORY / name)
    return [r for r in differences(current_mse(GOLDENS[name], overrides), golden, rtol) if not r[-1]]


def test_every_golden_file_is_listed():
    """No golden file sits unchecked, and none listed is missing."""
    assert {p.name for p in DIRECTORY.glob("*.json")} == set(GOLDENS)


@pytest.mark.parametrize("name", list(GOLDENS))
def test_suite_mse_matches_golden(name):
    """The main job (configs/paper.yaml, 60 s) and the hand-tuned suite over one period, with what
    it runs and with the former 10 Hz low-pass rate estimate (whose file is unchanged since it was
    the config's): each MSE (4.52) within its cell's measured tolerance (the golden file says how
    it was measured)."""
    golden, rtol = read_golden(DIRECTORY / name)
    rows = differences(current_mse(GOLDENS[name]), golden, rtol)
    if any(not r[-1] for r in rows):
        pytest.fail("MSE moved beyond its cell's tolerance (refresh on purpose with scripts/update_golden.py):\n"
                    + diff_table(rows))  # fmt: skip
    assert min(t for c in rtol.values() for v in c.values() for t in v) >= GOLDENS[name].floor


def _scaled(name: str, key: str) -> str:
    value = getattr(load_experiment(configs_dir() / GOLDENS[name].config).tuning, key)
    assert isinstance(value, float), f"tuning.{key} of {GOLDENS[name].config} is {value!r}, not one number"
    return f"tuning.{key}={value * 1.005!r}"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["paper.json", "paper_handtuned_short.json"])
@pytest.mark.parametrize("key", TUNING_KEYS)
def test_a_small_change_of_one_tuning_key_moves_a_cell_past_its_tolerance(name, key):
    """Each tuning key 0.5 % up alone (the IT2 footprint's half-width included), read from the
    golden's config, moves at least one cell past its tolerance."""
    change = _scaled(name, key)
    assert _moved(name, [change]), f"{change} moved no cell of {name} past its tolerance"


@pytest.mark.slow
def test_kd_up_two_thirds_of_a_percent_is_caught_on_the_handtuned_suite():
    """Kd 15 → 15.1 (+0.67 %), which the former single 1 % tolerance let through."""
    assert _moved("paper_handtuned_short.json", ["tuning.kd=15.1"])


def test_diff_table_flags_what_moved():
    """The failure report names the run, the joint and the change."""
    rtol = {"parallel": {"PD": [1e-4, 1e-4], "IT2 fixed": [1e-4, 1e-4]}}
    rows = differences(
        {"parallel": {"PD": [1.0, 2.0]}}, {"parallel": {"PD": [1.0, 1.0], "IT2 fixed": [0.5, 0.5]}}, rtol
    )
    table = diff_table(rows)
    assert "PD" in table and "+100.000%" in table and "missing" in table
    assert sum(not r[-1] for r in rows) == 3

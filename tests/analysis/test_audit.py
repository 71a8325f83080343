"""The arithmetic audit of the thesis's derived cells, against hand calculations and brute force."""

from __future__ import annotations

import numpy as np
import pytest

from mrrsim.analysis.audit import cells, improvement, interval
from mrrsim.config.loading import read_yaml
from mrrsim.resources import configs_dir
from mrrsim.robustness.printed import TABLES, table


def test_a_printed_number_stands_for_half_a_unit_either_side_of_its_last_digit():
    assert interval("0.0940") == pytest.approx((0.09395, 0.09405), abs=1e-15)
    assert interval("1.7380e-4") == pytest.approx((1.73795e-4, 1.73805e-4), abs=1e-18)
    assert interval("5") == (4.5, 5.5)
    assert interval("-9.38") == pytest.approx((-9.385, -9.375))


def test_hand_worked_cells():
    """By hand: Table 4.3 T1 fixed joint 1, (1.2478 − 0.7682)/1.2478 = 38.436 % (printed 38.44);
    Table 4.4 T1 varying joint 2, (0.5709 − 0.5129)/0.5709 = 10.159 % (printed 8.34); Table 5.12 at
    0.01, (0.0032 − 0.0004)/0.0032 = 87.5 %, and over the rounding (0.00315 − 0.00045)/0.00315 =
    85.71 % to (0.00325 − 0.00035)/0.00325 = 89.23 % (printed 77.08); Table 5.13 at 0.01,
    (0.0037 − 0.0012)/0.0037 = 67.57 % but 65.75 … 69.33 % within rounding, so the printed 67.32
    is consistent."""
    found = {(c.where, c.what): c for c in cells()}
    fixed = found["Table 4.3 (parallel)", "T1 fixed, joint 1"]
    assert fixed.implied == pytest.approx(38.436, abs=5e-4) and fixed.consistent
    varying = found["Table 4.4 (perpendicular)", "T1 varying, joint 2"]
    assert varying.implied == pytest.approx(10.159, abs=5e-4) and not varying.consistent
    a = found["Table 5.12", "Example 4A, ΔY_des = 0.01"]
    assert (a.implied, a.low, a.high) == pytest.approx((87.5, 85.714, 89.231), abs=1e-3) and not a.consistent
    b = found["Table 5.13", "Example 4A, deviated inputs, Δu = 0.01"]
    assert (b.implied, b.low, b.high) == pytest.approx((67.568, 65.753, 69.333), abs=1e-3) and b.consistent


def test_the_range_over_the_rounding_box_is_the_range_over_its_corners_by_brute_force():
    rng = np.random.default_rng(0)
    for base, other in (("0.0032", "0.0004"), ("2.8471", "2.6029"), ("0.0012", "1.7380e-4"), ("1", "3")):
        _, low, high = improvement(base, other)
        a = rng.uniform(*interval(base), 200_000)
        b = rng.uniform(*interval(other), 200_000)
        values = 100 * (a - b) / a
        assert low <= values.min() and values.max() <= high
        assert values.min() - low < 0.02 * (high - low) and high - values.max() < 0.02 * (high - low)


def test_every_inconsistent_cell_of_the_thesis():
    """The six cells no rounding of their printed primaries explains, each checked by hand:
    (0.5709 − 0.5129)/0.5709 = 10.16 % (8.34); (0.0032 − 0.0004)/0.0032 = 87.50 % (77.08);
    (0.0185 − 0.0145)/0.0185 = 21.62 % (16.61); (0.0201 − 0.0088)/0.0201 = 56.22 % (59.94);
    (0.0081 − 0.0066)/0.0066 = 22.73 % (44.26); (2.6029 − 2.8471)/2.8471 = −8.58 % (−9.38)."""
    bad = {(c.where, c.what, c.printed, round(c.implied, 2)) for c in cells() if not c.consistent}
    assert bad == {
        ("Table 4.4 (perpendicular)", "T1 varying, joint 2", "8.34", 10.16),
        ("Table 5.12", "Example 4A, ΔY_des = 0.01", "77.08", 87.5),
        ("Table 5.15", "Example 4B, ΔY_des = 0.05", "16.61", 21.62),
        ("Table 5.20", "Example 5, g, ΔY_des = 0.15", "59.94", 56.22),
        ("Table 5.7, ΔY_des = 0.05", "Example 2, input 1", "44.26", 22.73),
        ("Table 5.7, ΔY_des = 0.07", "Example 2, input 2", "-9.38", -8.58),
    }
    assert len(cells()) == 16 + sum(len(t.epi) for t in TABLES) + 3 + 10 + 15 + 4


@pytest.mark.parametrize(
    "config, key, name",
    [
        ("example_1a", None, "5.2"),
        ("example_1b", None, "5.4"),
        ("example_2", None, "5.7"),
        ("example_3", None, "5.10"),
        ("example_4a", "f", "5.12"),
        ("example_4a", None, "5.13"),
        ("example_4b", "f", "5.15"),
        ("example_4b", None, "5.16"),
        ("example_5", "f", "5.19"),
        ("example_5", "g", "5.20"),
        ("example_5", None, "5.21"),
    ],
)
def test_the_robustness_configs_quote_the_printed_tables(config, key, name):
    """The configs' thesis blocks (floats, for the reports) are the verbatim transcription's numbers."""
    data = read_yaml(configs_dir() / "robustness" / f"{config}.yaml")
    if key is not None:
        data = next(f for f in data["functions"] if f["name"] == key)
    printed = table(name)
    assert data["thesis"]["table"] == name
    assert data["thesis"]["e_t1"] == [float(v) for v in printed.e_t1]
    assert data["thesis"]["e_it2"] == [float(v) for v in printed.e_it2]

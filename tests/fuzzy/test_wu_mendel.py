"""Wu–Mendel uncertainty bounds (3.5)–(3.9) contain the exact type-reduced set."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mrrsim.fuzzy import CoverageError, kernels, wu_mendel
from oracles import brute_force_interval
from test_type_reduction import any_box, firing_box


@given(box=any_box())
def test_bounds_contain_exact_interval(box):
    """y̲_l ≤ y_l ≤ ȳ_l and y̲_r ≤ y_r ≤ ȳ_r, with [y_l, y_r] by brute force over 2^M corners."""
    lo, up, y = box
    y_l, y_r = brute_force_interval(lo, up, y)
    b = wu_mendel(lo, up, y)
    tol = 1e-10 * max(1.0, np.abs(y).max())
    assert b.y_left_lower - tol <= y_l <= b.y_left_upper + tol
    assert b.y_right_lower - tol <= y_r <= b.y_right_upper + tol


@given(box=st.integers(1, 8).flatmap(firing_box), data=st.data())
def test_bounds_contain_exact_interval_with_interval_consequents(box, data):
    """(3.1)-(3.8) with yⁱ_l < yⁱ_r."""
    lo, up, y = box
    spread = np.array(data.draw(st.lists(st.floats(0, 3), min_size=len(y), max_size=len(y))))
    y_l, y_r = brute_force_interval(lo, up, y - spread, y + spread)
    b = wu_mendel(lo, up, y - spread, y + spread)
    assert b.y_left_lower - 1e-10 <= y_l <= b.y_left_upper + 1e-10
    assert b.y_right_lower - 1e-10 <= y_r <= b.y_right_upper + 1e-10


def test_two_rule_hand_calculation():
    """f̲ = (0.2, 0.4), f̄ = (0.6, 0.8), y = (-1, 2), worked by hand from (3.10)-(3.16).

    y⁽⁰⁾ = 0.6/0.6 = 1, y⁽ᴹ⁾ = 1.0/1.4 = 5/7, so ȳ_l = 5/7 and y̲_r = max = 1.
    D = 0.8/(0.6·1.4) = 20/21; a = 0.4·3 = 1.2, b = 0.6·3 = 1.8, ab/(a+b) = 0.72;
    c = 0.8·3 = 2.4, d = 0.2·3 = 0.6, cd/(c+d) = 0.48.
    y̲_l = 5/7 - (20/21)·0.72 = 1/35 and ȳ_r = 1 + (20/21)·0.48 = 51/35.
    The exact interval is [0.2, 1.4]; taking min for y̲_r would give ȳ_r = 5/7 + 0.457 < 1.4.
    """
    b = wu_mendel([0.2, 0.4], [0.6, 0.8], [-1.0, 2.0])
    assert b.y_left_lower == pytest.approx(1 / 35)
    assert b.y_left_upper == pytest.approx(5 / 7)
    assert b.y_right_lower == pytest.approx(1.0)
    assert b.y_right_upper == pytest.approx(51 / 35)
    assert b.y == pytest.approx((1 / 35 + 5 / 7 + 1 + 51 / 35) / 4)  # (3.9)


def test_zero_denominator_corrections_are_zero():
    """At e = ė = 0 every rule output is 0, so a + b = c + d = 0: the corrections are 0, not NaN."""
    b = wu_mendel([0.2, 0.0, 0.5], [0.4, 0.3, 0.9], np.zeros(3))
    assert tuple(float(v) for v in b) == (0.0, 0.0, 0.0, 0.0)
    assert np.isfinite(b.y)


def test_uncovered_input_raises():
    """S̲ = 0 in (3.1)-(3.2): a CoverageError, not NaN bounds."""
    with pytest.raises(CoverageError):
        wu_mendel([0.0, 0.0], [0.5, 0.5], [1.0, 2.0])


@given(box=any_box())
def test_crisp_output_equals_the_closed_form_3_16(box):
    """For crisp consequents, Y_WM of (3.9) equals (3.16) as printed, written out here in full."""
    lo, up, y = box
    s_lo, s_up = lo.sum(), up.sum()
    d = (up - lo).sum() / s_lo / s_up
    y1, ym = y.min(), y.max()
    a, b = (lo * (y - y1)).sum(), (up * (ym - y)).sum()
    c, e = (up * (y - y1)).sum(), (lo * (ym - y)).sum()
    left = a * (b / (a + b)) if a + b > 0 else 0.0  # a·b/(a+b), in an order that cannot underflow
    right = c * (e / (c + e)) if c + e > 0 else 0.0
    expected = 0.5 * ((lo * y).sum() / s_lo + (up * y).sum() / s_up) - 0.25 * d * left + 0.25 * d * right
    assert float(wu_mendel(lo, up, y).y) == pytest.approx(expected, rel=1e-9, abs=1e-9 * max(1.0, np.abs(y).max()))


@given(box=any_box(), data=st.data())
def test_compiled_bounds_contain_the_exact_interval_and_equal_numpy(box, data):
    """The compiled Wu–Mendel kernel (mrrsim.fuzzy.kernels): its bounds contain [y_l, y_r] by brute
    force over 2^M corners and equal (3.5)–(3.8) as NumPy evaluates them, crisp and interval."""
    lo, up, y = box
    spread = np.array(data.draw(st.lists(st.floats(0, 3), min_size=len(y), max_size=len(y))))
    tol = 1e-10 * max(1.0, np.abs(y).max() + 3)
    for y_left, y_right in ((y, y), (y - spread, y + spread)):
        out = np.empty((1, 4))
        kernels.reduce_rows(kernels.WU_MENDEL, *(np.atleast_2d(v) for v in (lo, up, y_left, y_right)), out)
        y_l, y_r = brute_force_interval(lo, up, y_left, y_right)
        assert out[0, 0] - tol <= y_l <= out[0, 1] + tol and out[0, 2] - tol <= y_r <= out[0, 3] + tol
        np.testing.assert_allclose(out[0], list(wu_mendel(lo, up, y_left, y_right)), rtol=1e-12, atol=1e-12 * tol)

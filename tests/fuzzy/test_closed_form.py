"""The closed-form engines (3.25)–(3.29), Nie–Tan and the T1 weighted average (2.3)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mrrsim.fuzzy import CoverageError, nie_tan, tsk1, tsk2, tsk3, tsk4, tsk5, weighted_average
from test_type_reduction import firing_box

LO, UP, Y = np.array([0.2, 0.4]), np.array([0.6, 0.8]), np.array([-1.0, 2.0])


def test_hand_calculation():
    """L = 0.6, U = 1.0, S̲ = 0.6, S̄ = 1.4 for f̲ = (0.2, 0.4), f̄ = (0.6, 0.8), y = (-1, 2)."""
    assert tsk1(LO, UP, Y) == pytest.approx(1.6 / 2.0)  # (3.25)
    assert tsk2(LO, UP, Y, q=0.3) == pytest.approx(0.3 * 1.0 + 0.7 * (1.0 / 1.4))  # (3.26)
    assert tsk3(LO, UP, Y, q=0.3) == pytest.approx((0.3 * 0.6 + 0.7 * 1.0) / (0.3 * 0.6 + 0.7 * 1.4))  # (3.27)
    assert tsk4(LO, UP, Y, m=0.3, n=0.6) == pytest.approx((0.18 + 0.6) / (0.18 + 0.84))  # (3.28)
    assert tsk5(LO, UP, Y, m=0.3, n=0.6) == pytest.approx(0.3 + 0.6 / 1.4)  # (3.29)
    assert nie_tan(LO, UP, Y) == pytest.approx(((0.8) * -1 + (1.2) * 2) / 2.0)
    assert weighted_average(UP, Y) == pytest.approx(1.0 / 1.4)  # (2.3)


@given(box=st.integers(1, 10).flatmap(lambda m: firing_box(m, equal=True)), m=st.floats(0, 1))
def test_tsk5_with_no_footprint_and_unit_weights_is_t1(box, m):
    """(3.29) with f̲ = f̄ and m + n = 1 reduces to the T1 output (2.3) (Sec. 3.2)."""
    f, _, y = box
    t1 = sum(fi * yi for fi, yi in zip(f, y)) / sum(f)
    assert tsk5(f, f, y, m=m, n=1 - m) == pytest.approx(t1, rel=1e-12, abs=1e-12)
    assert weighted_average(f, y) == pytest.approx(t1, rel=1e-12, abs=1e-12)


@given(box=st.integers(1, 10).flatmap(firing_box))
def test_nie_tan_is_tsk1_and_average_of_firings(box):
    """Nie–Tan: the T1 output of the averaged firing strength (f̲ + f̄)/2, which is (3.25)."""
    lo, up, y = box
    assert nie_tan(lo, up, y) == pytest.approx(weighted_average((lo + up) / 2, y), rel=1e-12, abs=1e-12)


def test_batched_shapes():
    """(3.29) over leading batch axes (7, 3) equals the single-input call, row for row."""
    rng = np.random.default_rng(1)
    a, b = rng.random((2, 7, 3, 9))
    lo, up = np.minimum(a, b), np.maximum(a, b)
    y = rng.normal(size=(7, 3, 9))
    out = tsk5(lo, up, y, m=0.4, n=0.7)
    assert out.shape == (7, 3)
    assert out[4, 2] == pytest.approx(float(tsk5(lo[4, 2], up[4, 2], y[4, 2], 0.4, 0.7)))


@pytest.mark.parametrize("engine", [tsk1, nie_tan, lambda lo, up, y: tsk5(lo, up, y, 0.5, 0.5)])
def test_uncovered_input_raises_not_nan(engine):
    """S̲ = 0 in (3.25)/(3.29) or Σf = 0 in (2.3): a CoverageError, never a silent 0 or NaN."""
    with pytest.raises(CoverageError, match="lower"):
        engine(np.zeros(3), np.array([0.1, 0.0, 0.2]), np.ones(3))
    with pytest.raises(CoverageError):
        weighted_average(np.zeros(3), np.ones(3))

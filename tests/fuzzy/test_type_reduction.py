"""Exact KM, EKM and EIASC against brute force over all 2^M corners (Sec. 2.2, (2.15))."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mrrsim.fuzzy import CoverageError, eiasc, enhanced_karnik_mendel, karnik_mendel
from mrrsim.fuzzy import kernels
from oracles import brute_force_interval, exact_switch_points

REDUCERS = [karnik_mendel, enhanced_karnik_mendel, eiasc]

unit = st.floats(0.0, 1.0, allow_nan=False)
# Values on a coarse binary grid: exact in floating point, with frequent exact ties.
grid_unit = st.integers(0, 8).map(lambda k: k / 8)
grid_y = st.integers(-6, 6).map(lambda k: k / 2)


@st.composite
def firing_box(draw, m, values=unit, y_values=st.floats(-10, 10, allow_nan=False), equal=False):
    """(f_lower, f_upper, y) with 0 <= f_lower <= f_upper and sum(f_lower) > 0."""
    a = np.array(draw(st.lists(values, min_size=m, max_size=m)))
    b = a if equal else np.array(draw(st.lists(values, min_size=m, max_size=m)))
    lo, up = np.minimum(a, b), np.maximum(a, b)
    if lo.sum() < np.finfo(float).tiny:
        lo[draw(st.integers(0, m - 1))] = 0.5
        up = np.maximum(lo, up)
    y = np.array(draw(st.lists(y_values, min_size=m, max_size=m)))
    return lo, up, y


@st.composite
def any_box(draw):
    m = draw(st.integers(1, 10))
    kind = draw(st.sampled_from(["continuous", "grid", "equal", "zero_lower"]))
    if kind == "continuous":
        return draw(firing_box(m))
    if kind == "grid":
        return draw(firing_box(m, grid_unit, grid_y))
    if kind == "equal":
        return draw(firing_box(m, equal=True))
    lo, up, y = draw(firing_box(m, grid_unit, grid_y))
    zero = np.array(draw(st.lists(st.booleans(), min_size=m, max_size=m)))
    zero[np.argmax(lo)] = False
    lo = np.where(zero, 0.0, lo)
    return lo, up, y


@pytest.mark.parametrize("reduce", REDUCERS)
@given(box=any_box())
def test_equals_brute_force_over_all_corners(reduce, box):
    """y_l = min and y_r = max of Σfⁱyⁱ/Σfⁱ over all 2^M corners, (2.15)."""
    lo, up, y = box
    y_l, y_r = brute_force_interval(lo, up, y)
    out = reduce(lo, up, y)
    scale = 1e-12 * max(1.0, np.abs(y).max())
    assert out.y_left == pytest.approx(y_l, abs=scale)
    assert out.y_right == pytest.approx(y_r, abs=scale)
    assert out.y == pytest.approx(0.5 * (y_l + y_r), abs=scale)  # (2.22)


@pytest.mark.parametrize("reduce", REDUCERS)
@given(box=st.integers(1, 10).flatmap(lambda m: firing_box(m, grid_unit, grid_y)))
def test_switch_points_are_optimal_in_exact_arithmetic(reduce, box):
    """The reported L and R attain the exact optimum (Sec. 2.2 steps 3-5); exact KM reports the smallest."""
    lo, up, y = box
    y_l, y_r, big_l, big_r, left, right = exact_switch_points(lo, up, y)
    out = reduce(lo, up, y)
    assert left[int(out.switch_left) - 1] == y_l
    assert right[int(out.switch_right) - 1] == y_r
    if reduce is karnik_mendel:
        assert (int(out.switch_left), int(out.switch_right)) == (big_l, big_r)
        assert abs(float(out.y_left) - float(y_l)) < 1e-12
        assert abs(float(out.y_right) - float(y_r)) < 1e-12


def test_ties_report_smallest_switch_index():
    """Equal firing bounds make every switch point tie; KM reports L = R = 1 (Sec. 2.2)."""
    f = np.array([0.5, 0.25, 1.0, 0.75])
    y = np.array([-1.0, 0.5, 2.0, 3.0])
    out = karnik_mendel(f, f, y)
    assert out.switch_left == 1 and out.switch_right == 1
    t1 = (f * y).sum() / f.sum()
    assert out.y_left == pytest.approx(t1) and out.y_right == pytest.approx(t1)


def test_two_rule_hand_calculation():
    """f̲ = (0.2, 0.4), f̄ = (0.6, 0.8), y = (-1, 2): y_l = (0.6·-1 + 0.4·2)/1.0 = 0.2 at L = 1,
    y_r = (0.2·-1 + 0.8·2)/1.0 = 1.4 at R = 1."""
    for reduce in REDUCERS:
        out = reduce([0.2, 0.4], [0.6, 0.8], [-1.0, 2.0])
        assert (out.y_left, out.y_right) == (pytest.approx(0.2), pytest.approx(1.4))
        assert (out.switch_left, out.switch_right) == (1, 1)


@pytest.mark.parametrize("reduce", REDUCERS)
@given(box=st.integers(1, 8).flatmap(firing_box), data=st.data())
def test_interval_consequents(reduce, box, data):
    """A2-C1: y_l uses the left end points yⁱ_l and y_r the right ones yⁱ_r (2.15)."""
    lo, up, y = box
    spread = np.array(data.draw(st.lists(st.floats(0, 3), min_size=len(y), max_size=len(y))))
    y_l, y_r = brute_force_interval(lo, up, y - spread, y + spread)
    out = reduce(lo, up, y - spread, y + spread)
    assert out.y_left == pytest.approx(y_l, abs=1e-10)
    assert out.y_right == pytest.approx(y_r, abs=1e-10)


@pytest.mark.parametrize("reduce", REDUCERS)
@given(boxes=st.lists(st.integers(5, 5).flatmap(firing_box), min_size=1, max_size=6))
def test_batch_equals_row_by_row(reduce, boxes):
    """A batch of shape (B, M) gives, row for row, what single calls give."""
    lo, up, y = (np.stack(v) for v in zip(*boxes))
    batch = reduce(lo, up, y)
    for i in range(len(boxes)):
        single = reduce(lo[i], up[i], y[i])
        assert batch.y_left[i] == pytest.approx(float(single.y_left), abs=1e-12)
        assert batch.y_right[i] == pytest.approx(float(single.y_right), abs=1e-12)


def test_leading_batch_axes_and_shared_consequents():
    """Firing strengths (2, 3, M) with one (M,) consequent vector broadcast over the batch."""
    rng = np.random.default_rng(0)
    a, b = rng.random((2, 2, 3, 6))
    lo, up = np.minimum(a, b), np.maximum(a, b)
    y = rng.normal(size=6)
    out = karnik_mendel(lo, up, y)
    assert out.y_left.shape == (2, 3) and out.switch_right.shape == (2, 3)
    y_l, y_r = brute_force_interval(lo[1, 2], up[1, 2], y)
    assert out.y_left[1, 2] == pytest.approx(y_l) and out.y_right[1, 2] == pytest.approx(y_r)


@pytest.mark.parametrize("reduce", REDUCERS)
def test_negative_outputs_do_not_stop_early(reduce):
    """Every yⁱ < 0, so y_l < 0: an algorithm that stops on the sign of y_l would be wrong."""
    lo = np.array([0.1, 0.3, 0.2, 0.05, 0.4])
    up = np.array([0.9, 0.6, 0.8, 0.7, 0.5])
    y = np.array([-5.0, -4.0, -3.5, -2.0, -0.5])
    y_l, y_r = brute_force_interval(lo, up, y)
    out = reduce(lo, up, y)
    assert out.y_left == pytest.approx(y_l) and out.y_right == pytest.approx(y_r)


@pytest.mark.parametrize("reduce", REDUCERS)
def test_all_lower_zero_raises_coverage_error(reduce):
    """Σf̲ = 0: no silent 0 or NaN; the error names the batch index."""
    lo = np.array([[0.2, 0.1], [0.0, 0.0]])
    up = np.array([[0.5, 0.5], [0.3, 0.4]])
    with pytest.raises(CoverageError, match=r"batch index \(1,\)") as err:
        reduce(lo, up, [1.0, 2.0])
    assert err.value.indices == [(1,)] and err.value.bound == "lower"


def test_rejects_inverted_firing_interval():
    """f̲ > f̄ is not a firing interval (2.18)-(2.19): refused."""
    with pytest.raises(ValueError, match="f_lower <= f_upper"):
        karnik_mendel([0.5, 0.2], [0.4, 0.3], [0.0, 1.0])


def _compiled(code):
    """The compiled kernel (mrrsim.fuzzy.kernels) of one engine as a function of one box."""

    def reduce(lo, up, y_left, y_right=None):
        y_right = y_left if y_right is None else y_right
        out = np.empty((1, 2))
        rows = [np.atleast_2d(np.asarray(v, dtype=float)) for v in (lo, up, y_left, y_right)]
        kernels.reduce_rows(code, *rows, out)
        return out[0]

    return reduce


def test_ekm_steps_off_a_near_tie_on_both_paths():
    """A centroid that rounds just past the yᵏ it equals: y_l's first EKM step lands at
    −1.6249999999999998, which brackets its own k = 2 beside y = −1.625; the true y_l = −2.0
    (rule 4 alone at its upper firing) is at k = 1, by brute force. Found by hypothesis."""
    lo = np.array([0.0, 0.0, 0.0, 1.7134795099814562e-91])
    up = np.array([0.8217238014116868, 0.0, 0.0, 1.401298464324817e-45])
    y_left, y_right = np.array([-1.625, 0.0, 0.0, -2.0]), np.array([1.625, 0.0, 0.0, 2.0])
    assert brute_force_interval(lo, up, y_left, y_right) == (-2.0, 2.0)
    numpy = enhanced_karnik_mendel(lo, up, y_left, y_right)
    assert (numpy.y_left, numpy.y_right) == (-2.0, 2.0)
    assert _compiled(kernels.EKM)(lo, up, y_left, y_right).tolist() == [-2.0, 2.0]


@pytest.mark.parametrize("code", [kernels.KM, kernels.EKM, kernels.EIASC], ids=["km", "ekm", "eiasc"])
@given(box=any_box(), data=st.data())
def test_compiled_kernels_equal_brute_force_over_all_corners(code, box, data):
    """The compiled KM, EKM and EIASC: [y_l, y_r] of (2.15) by brute force over all 2^M corners,
    with crisp and with interval consequents."""
    lo, up, y = box
    spread = np.array(data.draw(st.lists(st.floats(0, 3), min_size=len(y), max_size=len(y))))
    scale = 1e-12 * max(1.0, np.abs(y).max() + 3)
    for y_left, y_right in ((y, y), (y - spread, y + spread)):
        y_l, y_r = brute_force_interval(lo, up, y_left, y_right)
        out = _compiled(code)(lo, up, y_left, y_right)
        assert out[0] == pytest.approx(y_l, abs=scale)
        assert out[1] == pytest.approx(y_r, abs=scale)

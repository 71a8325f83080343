"""Membership functions: values, analytic derivatives against finite differences, FOU checks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from mrrsim.fuzzy import (
    Gaussian,
    GaussianFarthestMean,
    GaussianPlateau,
    GeneralizedBell,
    IntervalSet,
    SectorWeight,
    Trapezoidal,
    VShape,
    gaussian_uncertain_mean,
    gaussian_uncertain_std,
    triangular,
)

xs = st.floats(-5, 5, allow_nan=False)
widths = st.floats(0.1, 3.0)
heights = st.floats(0.2, 1.0)


@st.composite
def membership_functions(draw):
    kinds = ["gauss", "trap", "tri", "left", "right", "bell", "plateau", "farthest", "v", "sector"]
    kind = draw(st.sampled_from(kinds))
    c = draw(st.floats(-2, 2))
    h = draw(heights)
    if kind == "gauss":
        return Gaussian(c, draw(widths), h)
    if kind == "bell":
        return GeneralizedBell(draw(widths), draw(st.floats(0.6, 4.0)), c, h)
    if kind == "v":
        return VShape(c, draw(widths), h)
    if kind == "sector":  # Chua's resistor: slope −2 inside |x| ≤ corner, 0.1 beyond
        shift, complement = draw(st.floats(-0.3, 0.3)), draw(st.sampled_from([0.0, 1.0]))
        return SectorWeight(-2.0, 0.1, draw(st.floats(0.3, 1.5)), -2.0, -0.23, shift, complement, h)
    if kind in ("plateau", "farthest"):
        cls = GaussianPlateau if kind == "plateau" else GaussianFarthestMean
        return cls(c, c + draw(st.floats(0, 2)), draw(widths), h)
    w = sorted(draw(st.lists(widths, min_size=3, max_size=3)))
    b, cc = c - w[0], c + w[0]
    a, d = b - w[1], cc + w[2]
    if kind == "tri":
        return triangular(b - w[1], c, cc + w[2], h)
    if kind == "left":
        return Trapezoidal(-np.inf, -np.inf, cc, d, h)
    if kind == "right":
        return Trapezoidal(a, b, np.inf, np.inf, h)
    return Trapezoidal(a, b, cc, d, h)


def _kinks(mf):
    if isinstance(mf, (Trapezoidal, VShape, SectorWeight)):
        return mf.breakpoints()
    if isinstance(mf, GaussianFarthestMean):
        return np.array([0.5 * (mf.left_mean + mf.right_mean)])
    if isinstance(mf, GaussianPlateau):  # C¹ there, but μ'' jumps, which spoils the difference
        return np.array([mf.left_mean, mf.right_mean])
    if isinstance(mf, GeneralizedBell):
        return np.array([mf.c])
    return np.array([])


@given(mf=membership_functions(), x=xs)
def test_derivative_equals_central_difference(mf, x):
    """∂μ/∂x, which (5.19)-(5.20) need, equals a central finite difference away from kinks."""
    h = 1e-6
    assume(np.all(np.abs(x - _kinks(mf)) > 1e-4))
    fd = (mf(x + h) - mf(x - h)) / (2 * h)
    assert float(mf.derivative(x)) == pytest.approx(float(fd), rel=1e-5, abs=1e-6)


def test_v_shape_is_the_triangles_complement_by_hand():
    """ "About ±2" around 0: μ(1) = 1/2, μ(±3) = 1, μ(0) = 0; ∂μ/∂x = ±1/2 inside, 0 outside; and
    1 − triangular(−2, 0, 2) everywhere (the pendulum's "about ±π/2" beside its "about 0")."""
    v = VShape(0.0, 2.0)
    assert (v(1.0), v(-3.0), v(3.0), v(0.0)) == (0.5, 1.0, 1.0, 0.0)
    assert (v.derivative(1.0), v.derivative(-1.0), v.derivative(2.5)) == (0.5, -0.5, 0.0)
    x = np.linspace(-5, 5, 1001)
    np.testing.assert_allclose(v(x), 1 - triangular(-2.0, 0.0, 2.0)(x), atol=1e-15)
    assert np.all(v.second_derivative(x) == 0) and sorted(v.breakpoints()) == [-2.0, 0.0, 2.0]
    with pytest.raises(ValueError, match="half_width must be finite and > 0"):
        VShape(0.0, 0.0)


def test_sector_weight_by_hand():
    """Chua's resistor (slope −2 inside |x| ≤ 1, 0.1 beyond) in the sector [−2, −0.23]: at x = 2,
    φ = g(2)/2 = (0.2 − 2.1)/2 = −0.95, so m = (−0.23 + 0.95)/1.77 = 0.40678; inside, φ = −2 and
    m = 1; m = 0 at |x| = 2.1/0.33 = 6.364; shifted by +0.1 it is 0.50678, its complement 0.59322."""
    m1 = SectorWeight(-2.0, 0.1, 1.0, -2.0, -0.23)
    assert m1(2.0) == pytest.approx(0.72 / 1.77) and m1(-2.0) == pytest.approx(0.72 / 1.77)
    assert m1(0.5) == 1.0 and m1(0.0) == 1.0 and m1(6.4) == 0.0 and m1(6.3) > 0
    assert SectorWeight(-2.0, 0.1, 1.0, -2.0, -0.23, 0.1)(2.0) == pytest.approx(0.72 / 1.77 + 0.1)
    assert SectorWeight(-2.0, 0.1, 1.0, -2.0, -0.23, 0.1, 1)(2.0) == pytest.approx(1 - 0.72 / 1.77 - 0.1)
    assert np.isclose(np.abs(m1.breakpoints()), 2.1 / 0.33).any()
    with pytest.raises(ValueError, match="corner > 0"):
        SectorWeight(-2.0, 0.1, 0.0, -2.0, -0.23)


def test_gaussian_hand_values():
    """μ = exp(-(x - c)²/(2σ²)): at one σ from the mean, exp(-1/2)."""
    mf = Gaussian(1.0, 2.0)
    assert mf(3.0) == pytest.approx(np.exp(-0.5))
    assert mf.derivative(3.0) == pytest.approx(-np.exp(-0.5) / 2.0)


def test_trapezoid_and_shoulders_hand_values():
    """Trapezoid, shoulders and triangle at hand-computed points (height 0.8 scales the trapezoid)."""
    trap = Trapezoidal(0.0, 1.0, 2.0, 4.0, height=0.8)
    assert trap([-1, 0.5, 1.5, 3.0, 5.0]).tolist() == pytest.approx([0, 0.4, 0.8, 0.4, 0])
    left = Trapezoidal(-np.inf, -np.inf, -1.0, 0.0)
    assert left([-100.0, -1.0, -0.25, 0.5]).tolist() == pytest.approx([1, 1, 0.25, 0])
    right = Trapezoidal(0.0, 1.0, np.inf, np.inf)
    assert right([-1.0, 0.25, 1.0, 100.0]).tolist() == pytest.approx([0, 0.25, 1, 1])
    assert triangular(-1, 0, 2)([-0.5, 0.0, 1.0]).tolist() == pytest.approx([0.5, 1.0, 0.5])


def test_generalized_bell_hand_values():
    """μ = 1/(1 + |(x - c)/a|^(2b)) is 1/2 at |x - c| = a and 1 at the centre."""
    mf = GeneralizedBell(a=2.0, b=1.5, c=1.0)
    assert mf(3.0) == pytest.approx(0.5)  # |(x-c)/a| = 1
    assert mf(1.0) == pytest.approx(1.0)


def test_banks_broadcast_over_any_batch_shape():
    """A bank of 3 sets on inputs of shape (4, 5, 1) gives (4, 5, 3), each set as alone."""
    bank = Gaussian([-1.0, 0.0, 1.0], [0.5, 0.3, 0.7])
    x = np.random.default_rng(0).normal(size=(4, 5, 1))
    out = bank(x)
    assert out.shape == (4, 5, 3)
    np.testing.assert_allclose(out[..., 1], Gaussian(0.0, 0.3)(x[..., 0]))
    stacked = Gaussian.stack([Gaussian(-1.0, 0.5), Gaussian([0.0, 1.0], [0.3, 0.7])])
    np.testing.assert_array_equal(stacked(x), out)


@pytest.mark.parametrize(
    "make",
    [
        lambda: Gaussian(0.0, 0.0),
        lambda: Gaussian(0.0, 1.0, height=1.5),
        lambda: Trapezoidal(0.0, -1.0, 1.0, 2.0),
        lambda: Trapezoidal(-np.inf, 0.0, 1.0, 2.0),
        lambda: Trapezoidal(0.0, 1.0, 2.0, np.inf),
        lambda: triangular(0.0, 0.0, 1.0),
        lambda: GeneralizedBell(-1.0, 1.0, 0.0),
        lambda: GaussianPlateau(1.0, 0.0, 1.0),
        lambda: Gaussian(np.nan, 1.0),
    ],
)
def test_invalid_parameters_raise(make):
    """Non-positive widths, heights outside (0, 1], unordered feet, NaN: errors at construction."""
    with pytest.raises(ValueError):
        make()


def test_uncertain_std_bounds_every_gaussian_in_between():
    """Fig. 5.1: every Gaussian with σ ∈ [σ_l, σ_u] lies between the lower and upper MFs."""
    s = gaussian_uncertain_std(0.5, 0.2, 0.4)
    x = np.linspace(-2, 3, 501)
    lower, upper = s.interval(x)
    for sigma in np.linspace(0.2, 0.4, 21):
        mu = np.exp(-((x - 0.5) ** 2) / (2 * sigma**2))
        assert np.all(lower <= mu + 1e-15) and np.all(mu <= upper + 1e-15)
    with pytest.raises(ValueError, match="sigma_lower <= sigma_upper"):
        gaussian_uncertain_std(0.0, 0.5, 0.4)


def test_uncertain_mean_is_envelope_of_shifted_gaussians():
    """Upper = sup and lower = inf over means c ∈ [m1, m2] of exp(-(x-c)²/(2σ²)), by brute force."""
    s = gaussian_uncertain_mean(-0.5, 1.0, 0.6)
    x = np.linspace(-3, 3, 601)
    family = np.exp(-((x[:, None] - np.linspace(-0.5, 1.0, 3001)) ** 2) / (2 * 0.6**2))
    lower, upper = s.interval(x)
    np.testing.assert_allclose(upper, family.max(axis=1), atol=1e-6)
    np.testing.assert_allclose(lower, family.min(axis=1), atol=1e-12)


def test_fou_with_lower_above_upper_is_rejected():
    """Building an IT2 set whose lower MF exceeds its upper one anywhere is an error."""
    with pytest.raises(ValueError, match="lower MF exceeds its upper MF"):
        IntervalSet(triangular(-1, 0, 1), triangular(-0.8, 0, 0.8))
    with pytest.raises(ValueError, match="lower MF exceeds"):
        # Heights fine at the peak, but the wider lower Gaussian exceeds in the tails.
        IntervalSet(Gaussian(0.0, 1.1, 0.9), Gaussian(0.0, 1.0))
    with pytest.raises(ValueError, match="lower MF exceeds"):
        IntervalSet(Trapezoidal(-np.inf, -np.inf, 0.0, 1.0), Trapezoidal(-np.inf, -np.inf, -0.5, 1.0))
    ok = IntervalSet(triangular(-0.8, 0, 0.8, height=0.6), triangular(-1, 0, 1))
    lo, up = ok.interval(np.linspace(-2, 2, 101))
    assert np.all(lo <= up)


def test_interval_derivative():
    """(∂μ̲/∂x, ∂μ̄/∂x) on the rising edges: height/(b - a) for each MF, as (5.19)-(5.20) use."""
    s = IntervalSet(triangular(-0.8, 0, 0.8, height=0.5), triangular(-1, 0, 1))
    d_lo, d_up = s.interval_derivative(-0.4)
    assert d_lo == pytest.approx(0.5 / 0.8) and d_up == pytest.approx(1.0)

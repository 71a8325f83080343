"""Interval type-2 fuzzy sets, each given by its lower and upper membership functions.

An IT2 set is bounded by two T1 functions, the lower μ̲ and the upper μ̄ (Definition 5,
Sec. 2.2.2); the footprint of uncertainty lies between them. Any pair of
:mod:`mrrsim.fuzzy.membership` functions with μ̲ ≤ μ̄ everywhere makes one (a lower
``height`` < 1 gives the usual triangular and trapezoidal FOUs); the two Gaussian families of
the IT2 literature have factories here.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.membership import (
    FloatArray,
    Gaussian,
    GaussianFarthestMean,
    GaussianPlateau,
    MembershipFunction,
)

#: Grid density and reach (in multiples of the breakpoints' span) of the FOU check.
_CHECK_POINTS = 4001
_CHECK_REACH = 10.0


@dataclasses.dataclass(frozen=True, eq=False)
class IntervalSet:
    """An IT2 set with lower MF ``lower`` and upper MF ``upper`` (μ̲ ≤ μ̄ is enforced).

    The check evaluates both functions at their breakpoints and on a dense grid reaching ten
    times their span beyond them. For piecewise-linear pairs (triangles, trapezoids) that is
    exact, since their difference is linear between breakpoints; for smooth pairs it is a
    fine sampling.

    Parameters
    ----------
    lower
        μ̲, the lower membership function.
    upper
        μ̄, the upper one.
    """

    lower: MembershipFunction
    upper: MembershipFunction

    def __post_init__(self) -> None:
        for name in ("lower", "upper"):
            if not isinstance(getattr(self, name), MembershipFunction):
                raise TypeError(f"IntervalSet.{name} must be a MembershipFunction, got {getattr(self, name)!r}")
        points = np.concatenate([self.lower.breakpoints(), self.upper.breakpoints()])
        lo, hi = points.min(), points.max()
        span = max(hi - lo, 1.0)
        grid = np.concatenate([points, np.linspace(lo - _CHECK_REACH * span, hi + _CHECK_REACH * span, _CHECK_POINTS)])
        shape = np.broadcast_shapes(np.shape(self.lower(0.0)), np.shape(self.upper(0.0)))
        grid = grid.reshape((-1,) + (1,) * len(shape))
        mu_lower, mu_upper = self.lower(grid), self.upper(grid)
        bad = mu_lower > mu_upper * (1.0 + 1e-12)
        if np.any(bad):
            where = np.unravel_index(np.argmax(mu_lower - mu_upper), np.broadcast(mu_lower, mu_upper).shape)
            x = grid.ravel()[where[0]]
            raise ValueError(
                f"IT2 set's lower MF exceeds its upper MF at x = {x:.6g} "
                f"(lower = {np.broadcast_to(mu_lower, bad.shape)[where]:.6g}, "
                f"upper = {np.broadcast_to(mu_upper, bad.shape)[where]:.6g}); "
                f"lower = {self.lower!r}, upper = {self.upper!r}"
            )

    def interval(self, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(μ̲(x), μ̄(x)).

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        return self.lower(x), self.upper(x)

    def interval_derivative(self, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(∂μ̲/∂x, ∂μ̄/∂x), as (5.19)–(5.20) need.

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        return self.lower.derivative(x), self.upper.derivative(x)


def gaussian_uncertain_std(mean: ArrayLike, sigma_lower: ArrayLike, sigma_upper: ArrayLike) -> IntervalSet:
    """Gaussian with fixed mean and standard deviation in [σ_l, σ_u] (Fig. 5.1, Sec. 5.5).

    The lower MF is the Gaussian with σ_l and the upper the one with σ_u, so σ_l ≤ σ_u.

    Parameters
    ----------
    mean
        The mean.
    sigma_lower, sigma_upper
        σ_l ≤ σ_u.
    """
    if np.any(np.asarray(sigma_lower, dtype=float) > np.asarray(sigma_upper, dtype=float)):
        raise ValueError(f"need sigma_lower <= sigma_upper, got {sigma_lower} > {sigma_upper}")
    return IntervalSet(Gaussian(mean, sigma_lower), Gaussian(mean, sigma_upper))


def gaussian_uncertain_mean(left_mean: ArrayLike, right_mean: ArrayLike, sigma: ArrayLike) -> IntervalSet:
    """Gaussian with fixed σ and mean uncertain in [left_mean, right_mean] (Mendel, 2001).

    Parameters
    ----------
    left_mean, right_mean
        The interval of the mean.
    sigma
        σ > 0.
    """
    return IntervalSet(
        GaussianFarthestMean(left_mean, right_mean, sigma), GaussianPlateau(left_mean, right_mean, sigma)
    )

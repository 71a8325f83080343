"""Closed-form IT2 TSK inference engines (3.25)–(3.29), Nie–Tan, and the T1 weighted average (2.3).

All take firing strengths of shape (..., M) and crisp rule outputs broadcastable to them, and
return the crisp output of shape (...). Write L = Σf̲ⁱyⁱ, U = Σf̄ⁱyⁱ, S̲ = Σf̲ⁱ, S̄ = Σf̄ⁱ.
Every IT2 engine here needs S̲ > 0 (which implies S̄ > 0) and raises
:class:`~mrrsim.fuzzy.coverage.CoverageError` otherwise, rather than return 0 or NaN.
Parameters (``m``, ``n``, ``q``) broadcast against the leading axes (...), so that each row of
a batch may have its own.

Each of these engines is linear in the rule outputs: y = Σφⁱyⁱ. The ``*_weights`` functions
give φ of shape (..., M), which is ∂y/∂yⁱ, the regressor of an adaptive law that tunes the
consequents (4.25)–(4.29); they take the firing strengths stacked as
:meth:`~mrrsim.fuzzy.rules.RuleBase.firing` gives them, f of shape (..., 2, M) with f̲ = f[..., 0, :]
and f̄ = f[..., 1, :].
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.coverage import require_coverage
from mrrsim.fuzzy.membership import FloatArray


def _lower_upper_sums(
    f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(L, U, S̲, S̄), after checking that the lower firing strengths cover the input."""
    f_lower, f_upper, y = np.asarray(f_lower, dtype=float), np.asarray(f_upper, dtype=float), np.asarray(y, dtype=float)
    s_lower = f_lower.sum(axis=-1)
    require_coverage(s_lower, "lower")
    return np.vecdot(f_lower, y), np.vecdot(f_upper, y), s_lower, f_upper.sum(axis=-1)


def tsk1(f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike) -> FloatArray:
    """(3.25): (L + U) / (S̲ + S̄).

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y
        The rules' crisp outputs, broadcastable to (..., M).
    """
    lo, up, s_lo, s_up = _lower_upper_sums(f_lower, f_upper, y)
    return (lo + up) / (s_lo + s_up)


def nie_tan(f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike) -> FloatArray:
    """Nie–Tan: Σ(f̲ⁱ + f̄ⁱ)yⁱ / Σ(f̲ⁱ + f̄ⁱ); for crisp consequents it is exactly TSK1 (3.25).

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y
        The rules' crisp outputs, broadcastable to (..., M).
    """
    return tsk1(f_lower, f_upper, y)


def tsk4(f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike, m: ArrayLike, n: ArrayLike) -> FloatArray:
    """(3.28): (m·L + n·U) / (m·S̲ + n·S̄).

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y
        The rules' crisp outputs, broadcastable to (..., M).
    m
        m, the weight of the lower-firing term, broadcast against the leading axes.
    n
        n, the weight of the upper-firing term, likewise.
    """
    lo, up, s_lo, s_up = _lower_upper_sums(f_lower, f_upper, y)
    return (m * lo + n * up) / (m * s_lo + n * s_up)


def tsk5(f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike, m: ArrayLike, n: ArrayLike) -> FloatArray:
    """(3.29), the m/n engine of Chapters 3–5 (BMM elsewhere): m·L/S̲ + n·U/S̄.

    ``m`` weights the lower-firing term and ``n`` the upper one (Proposition 1). With
    f̲ = f̄ and m + n = 1 it is the T1 output (2.3).

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y
        The rules' crisp outputs, broadcastable to (..., M).
    m
        m, the weight of the lower-firing term, broadcast against the leading axes.
    n
        n, the weight of the upper-firing term, likewise.
    """
    lo, up, s_lo, s_up = _lower_upper_sums(f_lower, f_upper, y)
    return m * lo / s_lo + n * up / s_up


def tsk2(f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike, q: ArrayLike) -> FloatArray:
    """(3.26): q·L/S̲ + (1 − q)·U/S̄, which is TSK5 with m = q, n = 1 − q.

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y
        The rules' crisp outputs, broadcastable to (..., M).
    q
        q in [0, 1], broadcast against the leading axes.
    """
    return tsk5(f_lower, f_upper, y, q, 1.0 - np.asarray(q, dtype=float))


def tsk3(f_lower: ArrayLike, f_upper: ArrayLike, y: ArrayLike, q: ArrayLike) -> FloatArray:
    """(3.27): (q·L + (1 − q)·U) / (q·S̲ + (1 − q)·S̄), which is TSK4 with m = q, n = 1 − q.

    Parameters
    ----------
    f_lower, f_upper
        Lower and upper firing strengths, (..., M).
    y
        The rules' crisp outputs, broadcastable to (..., M).
    q
        q in [0, 1], broadcast against the leading axes.
    """
    return tsk4(f_lower, f_upper, y, q, 1.0 - np.asarray(q, dtype=float))


def _firing_sums(f: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The stacked firing f (..., 2, M) and its sums (S̲, S̄) of shape (..., 2, 1), after checking S̲ > 0."""
    f = np.asarray(f, dtype=float)
    s = f.sum(axis=-1, keepdims=True)
    require_coverage(s[..., 0, 0], "lower")
    return f, s


def tsk1_weights(f: ArrayLike) -> FloatArray:
    """φ of (3.25) and of Nie–Tan: (f̲ⁱ + f̄ⁱ) / (S̲ + S̄)."""
    f, s = _firing_sums(f)
    return (f[..., 0, :] + f[..., 1, :]) / (s[..., 0, :] + s[..., 1, :])


def tsk4_weights(f: ArrayLike, m: ArrayLike, n: ArrayLike) -> FloatArray:
    """φ of (3.28): (m·f̲ⁱ + n·f̄ⁱ) / (m·S̲ + n·S̄)."""
    f, s = _firing_sums(f)
    m, n = np.asarray(m, dtype=float)[..., None], np.asarray(n, dtype=float)[..., None]
    return (m * f[..., 0, :] + n * f[..., 1, :]) / (m * s[..., 0, :] + n * s[..., 1, :])


def tsk5_weights(f: ArrayLike, m: ArrayLike, n: ArrayLike) -> FloatArray:
    """φ of (3.29): m·w̲ⁱ + n·w̄ⁱ with w̲ⁱ = f̲ⁱ/S̲, w̄ⁱ = f̄ⁱ/S̄, so that (4.7) is Σφⁱuⁱ."""
    f, s = _firing_sums(f)
    w = f / s
    return w[..., 0, :] * np.asarray(m, dtype=float)[..., None] + w[..., 1, :] * np.asarray(n, dtype=float)[..., None]


def tsk2_weights(f: ArrayLike, q: ArrayLike) -> FloatArray:
    """φ of (3.26): TSK5's with m = q, n = 1 − q."""
    return tsk5_weights(f, q, 1.0 - np.asarray(q, dtype=float))


def tsk3_weights(f: ArrayLike, q: ArrayLike) -> FloatArray:
    """φ of (3.27): TSK4's with m = q, n = 1 − q."""
    return tsk4_weights(f, q, 1.0 - np.asarray(q, dtype=float))


def normalised_firing(f: ArrayLike, bound: str = "lower") -> FloatArray:
    """w = fⁱ/Σf over the last axis, the normalised firing strengths of (3.109) and (5.2)–(5.3);
    raises :class:`~mrrsim.fuzzy.CoverageError` naming ``bound`` where Σf is not positive.

    Parameters
    ----------
    f
        Firing strengths, (..., M).
    bound
        Which they are, ``"lower"`` or ``"upper"``, for the error.
    """
    f = np.asarray(f, dtype=float)
    s = f.sum(axis=-1, keepdims=True)
    require_coverage(s[..., 0], bound)
    return f / s


def weighted_average_weights(f: ArrayLike) -> FloatArray:
    """φ of the T1 output (2.3): fⁱ / Σf, from the lower (= T1) firing strengths."""
    return normalised_firing(np.asarray(f, dtype=float)[..., 0, :])


def weighted_average(f: ArrayLike, y: ArrayLike) -> FloatArray:
    """T1 TSK output (2.3): Σfⁱyⁱ / Σfⁱ; needs Σfⁱ > 0.

    Parameters
    ----------
    f
        Type-1 firing strengths, (..., M).
    y
        The rules' outputs, broadcastable to (..., M).
    """
    f, y = np.asarray(f, dtype=float), np.asarray(y, dtype=float)
    s = f.sum(axis=-1)
    require_coverage(s, "lower")
    return np.vecdot(f, y) / s

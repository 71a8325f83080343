"""TSK consequents by least squares for the m/n engine: Y = (mφ̲ + nφ̄)θ, (3.42)–(3.53), (5.44).

With normalised lower and upper firing strengths w̲ⁱ = f̲ⁱ/Σf̲ and w̄ⁱ = f̄ⁱ/Σf̄ at each of p
samples, φ̲ = [w̲¹ … w̲ᴹ, w̲¹x₁ … w̲ᴹx₁, …, w̲¹x_n … w̲ᴹx_n] (3.49), φ̄ likewise (3.50), and
θ = [a¹₀ … aᴹ₀, a¹₁ … aᴹ₁, …] (3.51). For given m and n, θ is the least-squares solution of
(3.52) and e_t the sum of squared residuals (3.53).

Only m/(m + n) is identifiable: (cm, cn) with θ/c gives the same outputs for any c > 0, so the
error of Algorithm 1 is constant along rays of (m, n).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.membership import FloatArray


def regressors(f_lower: ArrayLike, f_upper: ArrayLike, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """φ̲ and φ̄ (p, M(n + 1)) from firing strengths (p, M) and inputs x (p, n)."""
    fl, fu, xv = (np.asarray(v, dtype=float) for v in (f_lower, f_upper, x))
    if fl.shape != fu.shape or fl.ndim != 2 or xv.ndim != 2 or xv.shape[0] != fl.shape[0]:
        raise ValueError(f"need firing strengths (p, M) and inputs (p, n): got {fl.shape}, {fu.shape}, {xv.shape}")
    ones = np.concatenate([np.ones((len(xv), 1)), xv], axis=1)  # [1, x₁, …, x_n]

    def phi(f: FloatArray) -> FloatArray:
        total = f.sum(axis=1, keepdims=True)
        if not (total > 0).all():
            raise ValueError("every sample must fire at least one rule")
        w = f / total
        return (ones[:, :, None] * w[:, None, :]).reshape(len(xv), -1)

    return phi(fl), phi(fu)


def least_squares(
    phi_lower: FloatArray, phi_upper: FloatArray, y: ArrayLike, m: float, n: float
) -> tuple[FloatArray, float]:
    """θ minimising ‖Y − (mφ̲ + nφ̄)θ‖² (3.52), and that e_t (3.53)."""
    y = np.asarray(y, dtype=float)
    A = m * phi_lower + n * phi_upper
    theta, *_ = np.linalg.lstsq(A, y, rcond=None)
    return theta, float(np.sum((y - A @ theta) ** 2))


def algorithm1(
    phi_lower: FloatArray, phi_upper: FloatArray, y: ArrayLike, m_grid: ArrayLike, n_grid: ArrayLike
) -> tuple[float, float, FloatArray, float, FloatArray]:
    """Algorithm 1 on a uniform grid: (m, n, θ, e_t) of least e_t, and e_t over the grid
    (rows n, columns m)."""
    m_grid, n_grid = np.asarray(m_grid, dtype=float), np.asarray(n_grid, dtype=float)
    errors = np.empty((len(n_grid), len(m_grid)))
    best = None
    for r, n in enumerate(n_grid):
        for k, m in enumerate(m_grid):
            theta, error = least_squares(phi_lower, phi_upper, y, m, n)
            errors[r, k] = error
            if best is None or error < best[3]:
                best = (float(m), float(n), theta, error)
    return (*best, errors)

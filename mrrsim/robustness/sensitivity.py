"""First-order sensitivity of an IT2 (or T1) TSK system with the m/n engine to its inputs, (5.19)–(5.23).

Y(x) = mΣw̲ᵢyᵢ + nΣw̄ᵢyᵢ (5.4) with w̲ᵢ = f̲ⁱ/Σf̲ and w̄ᵢ = f̄ⁱ/Σf̄ (5.2)–(5.3), product t-norm and
first-order consequents yᵢ = aᵢ₀ + Σⱼaᵢⱼxⱼ. Its deviation for small input deviations is
ΔY ≈ Σⱼ(Xˡⱼ + Xᵘⱼ)Δxⱼ (5.21), with Xˡⱼ = Σᵢ[m w̲ᵢ ∂yᵢ/∂xⱼ + m yᵢ ∂w̲ᵢ/∂xⱼ] (5.19) and Xᵘⱼ the same
with n and w̄ (5.20). The derivatives of the weights come from the membership functions'
analytic derivatives: ∂f̲ᵢ/∂xⱼ = μ̲ᵢⱼ′(xⱼ)·Πₖ≠ⱼ μ̲ᵢₖ(xₖ) and ∂w̲ᵢ/∂xⱼ = (∂f̲ᵢ/∂xⱼ − w̲ᵢΣₖ∂f̲ₖ/∂xⱼ)/Σf̲.
A T1 system (Note 1) is the case f̲ = f̄ with m + n = 1.

Second order (Appendix C.2, derived again here since its formulas are lost in the text):
ΔY ≈ gᵀΔx + ½ΔxᵀHΔx with H = ∂²Y/∂x² = mΣᵢ[yᵢ∂²w̲ᵢ + ∂w̲ᵢ aᵢᵀ + aᵢ∂w̲ᵢᵀ] + (n, w̄ likewise), where,
with S = Σf: ∂²wᵢ/∂xⱼ∂xₖ = (∂²fᵢ − ∂ₖwᵢ∂ⱼS − ∂ⱼwᵢ∂ₖS − wᵢ∂²ⱼₖS)/S, and for the product t-norm
∂²fᵢ/∂xⱼ∂xₖ = μᵢⱼ′μᵢₖ′Πₗ≠ⱼ,ₖμᵢₗ (j ≠ k) or μᵢⱼ″Πₗ≠ⱼμᵢₗ (j = k).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy import IntervalSet, RuleBase
from mrrsim.fuzzy.membership import FloatArray


def _memberships(base: RuleBase, x: FloatArray, second: bool = False) -> tuple[FloatArray, ...]:
    """Lower and upper μ, μ′ (and μ″ with ``second``) of every rule's set on every input, each (P, M, n)."""
    P, (M, n) = len(x), base.antecedents.shape
    out = [np.empty((P, M, n)) for _ in range(6 if second else 4)]
    for j in range(n):
        for i in range(M):
            term = base.terms[j][base.antecedents[i, j]]
            lower, upper = (term.lower, term.upper) if isinstance(term, IntervalSet) else (term, term)
            xs = x[:, j]
            out[0][:, i, j], out[1][:, i, j] = lower(xs), upper(xs)
            out[2][:, i, j], out[3][:, i, j] = lower.derivative(xs), upper.derivative(xs)
            if second:
                out[4][:, i, j], out[5][:, i, j] = lower.second_derivative(xs), upper.second_derivative(xs)
    return tuple(out)


def _weights_and_gradient(mu: FloatArray, dmu: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Normalised weights (P, M) and their gradient (P, M, n) from product firing."""
    n = mu.shape[2]
    f = mu.prod(axis=2)
    # ∂fᵢ/∂xⱼ = μ′ᵢⱼ Πₖ≠ⱼ μᵢₖ, without dividing by μᵢⱼ (which may be 0).
    others = np.stack([np.prod(np.delete(mu, j, axis=2), axis=2) for j in range(n)], axis=2)
    df = dmu * others
    total = f.sum(axis=1, keepdims=True)
    if not (total > 0).all():
        raise ValueError("every point must fire at least one rule (the firing strengths sum to 0)")
    w = f / total
    dw = (df - w[:, :, None] * df.sum(axis=1, keepdims=True)) / total[:, :, None]
    return w, dw


def _check(base: RuleBase, x: ArrayLike) -> FloatArray:
    if base.tnorm != "product":
        raise ValueError("the sensitivity of (5.19)-(5.20) is derived for the product t-norm")
    if base.consequents.is_interval:
        raise ValueError("the sensitivity needs crisp consequents (A2-C0)")
    x = np.atleast_2d(np.asarray(x, dtype=float))
    if x.shape[-1] != base.n_inputs or x.ndim != 2:
        raise ValueError(f"x must be (points, {base.n_inputs}), got shape {x.shape}")
    if not len(x):
        raise ValueError("x is empty: give at least one point")
    if not np.isfinite(x).all():
        raise ValueError("x must be finite")
    return x


def sensitivities(base: RuleBase, m: float, n: float, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Xˡ (5.19) and Xᵘ (5.20) at every point, each (P, n): ∂Y/∂x = Xˡ + Xᵘ.

    Parameters
    ----------
    base
        The rule base.
    m, n
        The m/n engine's weights.
    x
        The points (P, n).
    """
    x = _check(base, x)
    mu_l, mu_u, dmu_l, dmu_u = _memberships(base, x)
    w_l, dw_l = _weights_and_gradient(mu_l, dmu_l)
    w_u, dw_u = _weights_and_gradient(mu_u, dmu_u)
    y = base.rule_outputs(x)[0]  # (P, M)
    a = base.consequents.coefficients
    dy = np.broadcast_to(
        a[:, 1:] if a.shape[1] > 1 else np.zeros((a.shape[0], x.shape[1])), (len(x),) + (a.shape[0], x.shape[1])
    )
    X_l = m * (np.einsum("pi,pij->pj", w_l, dy) + np.einsum("pi,pij->pj", y, dw_l))
    X_u = n * (np.einsum("pi,pij->pj", w_u, dy) + np.einsum("pi,pij->pj", y, dw_u))
    return X_l, X_u


def deviation(base: RuleBase, m: float, n: float, x: ArrayLike, dx: ArrayLike) -> FloatArray:
    """ΔY ≈ Σⱼ(Xˡⱼ + Xᵘⱼ)Δxⱼ (5.21) at every point, shape (P,).

    Parameters
    ----------
    base
        The rule base.
    m, n
        The m/n engine's weights.
    x
        The points (P, n).
    dx
        The input deviations Δx, (P, n) or (n,).
    """
    X_l, X_u = sensitivities(base, m, n, x)
    return ((X_l + X_u) * np.asarray(dx, dtype=float)).sum(axis=-1)


def _weights_hessian(mu: FloatArray, dmu: FloatArray, ddmu: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Weights (P, M), their gradient (P, M, n) and Hessian (P, M, n, n) from product firing."""
    P, M, n = mu.shape
    w, dw = _weights_and_gradient(mu, dmu)
    f = mu.prod(axis=2)
    ddf = np.empty((P, M, n, n))
    for j in range(n):
        for k in range(n):
            rest = [l for l in range(n) if l not in (j, k)]
            others = np.prod(mu[:, :, rest], axis=2) if rest else np.ones((P, M))
            ddf[:, :, j, k] = (ddmu[:, :, j] if j == k else dmu[:, :, j] * dmu[:, :, k]) * others
    others = np.stack([np.prod(np.delete(mu, j, axis=2), axis=2) for j in range(n)], axis=2)
    dS = (dmu * others).sum(axis=1)  # (P, n)
    S = f.sum(axis=1)[:, None, None, None]
    ddS = ddf.sum(axis=1)  # (P, n, n)
    ddw = (
        ddf
        - dw[:, :, None, :] * dS[:, None, :, None]
        - dw[:, :, :, None] * dS[:, None, None, :]
        - w[:, :, None, None] * ddS[:, None, :, :]
    ) / S
    return w, dw, ddw


def hessian(base: RuleBase, m: float, n: float, x: ArrayLike) -> FloatArray:
    """H = ∂²Y/∂x² at every point, (P, n, n) (Appendix C.2, derived in the module docstring).

    Parameters
    ----------
    base
        The rule base.
    m, n
        The m/n engine's weights.
    x
        The points (P, n).
    """
    x = _check(base, x)
    mu_l, mu_u, dmu_l, dmu_u, ddmu_l, ddmu_u = _memberships(base, x, second=True)
    y = base.rule_outputs(x)[0]
    a = base.consequents.coefficients
    slopes = a[:, 1:] if a.shape[1] > 1 else np.zeros((a.shape[0], x.shape[1]))
    out = np.zeros((len(x), x.shape[1], x.shape[1]))
    for weight, (mu, dmu, ddmu) in ((m, (mu_l, dmu_l, ddmu_l)), (n, (mu_u, dmu_u, ddmu_u))):
        _, dw, ddw = _weights_hessian(mu, dmu, ddmu)
        cross = np.einsum("pij,ik->pjk", dw, slopes)
        out += weight * (np.einsum("pi,pijk->pjk", y, ddw) + cross + cross.transpose(0, 2, 1))
    return out


def second_order_deviation(base: RuleBase, m: float, n: float, x: ArrayLike, dx: ArrayLike) -> FloatArray:
    """ΔY ≈ gᵀΔx + ½ΔxᵀHΔx at every point, (P,).

    Parameters
    ----------
    base
        The rule base.
    m, n
        The m/n engine's weights.
    x
        The points (P, n).
    dx
        The input deviations Δx, (P, n) or (n,).
    """
    dx = np.broadcast_to(np.asarray(dx, dtype=float), np.shape(np.atleast_2d(x)))
    return deviation(base, m, n, x, dx) + 0.5 * np.einsum("pj,pjk,pk->p", dx, hessian(base, m, n, x), dx)

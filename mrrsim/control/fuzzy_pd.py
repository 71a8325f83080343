"""The fuzzy-PD law of Sec. 4.2–4.3, fixed or adapted consequents, batched in every parameter.

τ = u_PD + K_u·y(e_n, ė_n): the PD part (4.23) plus a 9-rule T1 or IT2 TSK controller of the
normalised error and rate, e_n = e/e_range and ė_n = ė/ė_range clipped to [-1, 1] (Sec. 4.2.2).
Every row of the law is one controller with its own Kp, Kd, K_u, ranges, engine parameters
(m, n, q), sets, consequents, Λ, F and adaptation law; rows of T1 and IT2 sets stack (a T1 set
is an IT2 set with lower = upper).

For an engine linear in the rule outputs (tsk1–5, nie_tan, t1) the output is y = XΘ. With the
engine's weights φⁱ (for TSK5, φⁱ = m·w̲ⁱ + n·w̄ⁱ, w̲ⁱ = f̲ⁱ/Σf̲, w̄ⁱ = f̄ⁱ/Σf̄) a joint's
regressor is X = [φⁱe_n]ᵢ ⊕ [φⁱė_n]ᵢ and Θ = [a¹₁ … aᴹ₁, a¹₂ … aᴹ₂] (4.27), so that X·Θ₀, with
Θ₀ the configured consequents (Table 4.2 by default), is exactly (4.7). This is the reading of
the missing (4.28)–(4.29); T1 sets under TSK5 give φⁱ = (m + n)·wⁱ, the T1 controller scaled by
k = m + n (Sec. 4.4.1). Other engines (km, ekm, eiasc, wu_mendel) evaluate the rule outputs
uⁱ = aⁱ₁e_n + aⁱ₂ė_n directly and cannot adapt.

``adaptation`` per row:

- ``"none"``: Θ = Θ₀ throughout (the fixed-parameter controller).
- ``"gradient"``: Θ̇ = F⁻¹Xᵀr, integrated over each control period, with the filtered error
  r = ė_n + Λe_n (4.10) in the normalised units of X: the usual adaptive law, which starts
  from the configured parameters and adjusts them "in a real-time process" (Sec. 4.2.3).
- ``"algebraic"``: Θ = F⁻¹Xᵀr each tick. This is (4.50) read literally, and what the
  derivation asks for when it sets Xᵀr − FΘ = 0 in (4.39); then u_fuzzy = XF⁻¹Xᵀr and Θ₀
  plays no part (Sec. 4.5 notes insensitivity to the initial parameters).

A gradient row may add a robust modification (:mod:`mrrsim.control.robust`): ``sigma`` (σ),
``nu`` (ν of e-modification), ``radius`` (M of the projection) and ``dead_zone`` (δ on r, per
joint); 0, 0, ∞ and 0 leave the plain law.

``shared`` per row: one Θ for all joints, as (4.25) prints it (Xᵀr then sums over joints;
``theta`` still reports it per joint), or one Θ per joint (False: decentralised, as "for each
joint" in the text suggests).

``compensator``: the RBF network u_e of (4.22) that approximates V_m(q, q̇)(q̇_d + Λe) (4.34)
(:mod:`mrrsim.control.compensator`), for every row, added to τ; None (the default) omits it, as
the thesis's experiments do (Sec. 4.4.1: its magnitude is small for the sinusoidal references
used). With it, the law ``reads_state`` (q, q̇, q̇_d).
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.control.compensator import RBFCompensator
from mrrsim.control.laws import ControlLaw, FloatArray, JointState, Parts
from mrrsim.control.pd import PD
from mrrsim.control.robust import dead_zoned, projected
from mrrsim.fuzzy import RuleBase, resolve_engine

ADAPTATION_LAWS = ("none", "gradient", "algebraic")
_ADAPTED_PARTS = frozenset({"r", "theta"})


class FuzzyPD(ControlLaw):
    """Rows of τ = u_PD + K_u·y(e_n, ė_n); see the module docstring for y, X, Θ and the laws.

    ``rule_bases``: one 9-rule base over (e_n, ė_n) per row, with first-order consequents
    without offsets (4.1). ``kp``, ``kd``, ``gain`` (K_u, N·m per unit), ``e_scale`` (rad),
    ``e_dot_scale`` (rad/s) and ``lam`` (Λ) broadcast to (rows, J); ``params`` are the engine's,
    each a number or one per row; ``adaptation`` and ``shared`` are one value or one per row; ``f``
    is F (a scalar f for F = f·I, an array of 2M diagonal entries or a 2M×2M positive definite
    matrix) for every row, or a list with each row's F.

    With a single row, the law runs any batch (every run with that row's parameters).
    """

    def __init__(
        self,
        rule_bases: Sequence[RuleBase],
        engine: str,
        kp: ArrayLike,
        kd: ArrayLike,
        gain: ArrayLike,
        e_scale: ArrayLike,
        e_dot_scale: ArrayLike,
        params: Mapping[str, ArrayLike] | None = None,
        lam: ArrayLike = 0.0,
        adaptation: str | Sequence[str] = "none",
        shared: bool | Sequence[bool] = False,
        f: ArrayLike | Sequence[ArrayLike] = 10.0,
        sigma: ArrayLike = 0.0,
        nu: ArrayLike = 0.0,
        radius: ArrayLike = np.inf,
        dead_zone: ArrayLike = 0.0,
        compensator: RBFCompensator | None = None,
    ) -> None:
        rows = len(rule_bases)
        if rows < 1:
            raise ValueError("a fuzzy-PD law needs at least one row")
        self.pd = PD(kp, kd)
        self.gain, self.lam = np.asarray(gain, dtype=float), np.asarray(lam, dtype=float)
        self.e_scale, self.e_dot_scale = np.asarray(e_scale, dtype=float), np.asarray(e_dot_scale, dtype=float)
        if np.any(self.e_scale <= 0) or np.any(self.e_dot_scale <= 0):
            raise ValueError("normalisation ranges must be > 0")
        self.engine = resolve_engine(engine)
        params = dict(params or {})
        if set(params) != set(self.engine.params):
            raise ValueError(f"engine {engine!r} takes parameters {list(self.engine.params)}, got {sorted(params)}")
        self.params = {k: np.array(_per_row(v, rows, k), dtype=float)[:, None] for k, v in params.items()}  # vs (B, J)
        self.rule_base = RuleBase.stack_rows(rule_bases)
        a = self.rule_base.consequents.coefficients  # (rows, M, 3)
        if a.shape[-1] != 3 or np.any(a[..., 0] != 0) or self.rule_base.consequents.is_interval:
            raise ValueError("the rule bases need crisp first-order consequents aⁱ₁e_n + aⁱ₂ė_n without offsets (4.1)")
        self.theta0 = np.swapaxes(a[..., 1:], -1, -2).reshape(rows, -1)  # [a¹₁ … aᴹ₁, a¹₂ … aᴹ₂]
        self.adaptation = tuple(_per_row(adaptation, rows, "adaptation"))
        for law in self.adaptation:
            if law not in ADAPTATION_LAWS:
                raise ValueError(f"adaptation law must be one of {ADAPTATION_LAWS}, got {law!r}")
        self._adapts = np.array([law != "none" for law in self.adaptation])
        self._any_adapts = bool(self._adapts.any())
        if self._any_adapts and not self.engine.linear:
            raise ValueError(f"engine {engine!r} is not linear in the consequents, so they cannot adapt")
        self._gradient = np.array([law == "gradient" for law in self.adaptation], dtype=float)[:, None, None]
        self._algebraic = np.array([law == "algebraic" for law in self.adaptation])[:, None, None]
        self._shared = np.array(_per_row(shared, rows, "shared"), dtype=bool)[:, None, None]
        self._any_shared, self._any_algebraic = bool(self._shared.any()), bool(self._algebraic.any())
        self._f_inv_diag, self._f_inv_t = _inverse_gains(f, rows, self.theta0.shape[1])
        self._sigma, self._nu, self._radius = (
            np.array(_per_row(v, rows, k), dtype=float)[:, None, None]
            for k, v in (("sigma", sigma), ("nu", nu), ("radius", radius))
        )
        self._dead_zone = np.asarray(dead_zone, dtype=float)  # vs r (B, J)
        if np.any(self._sigma < 0) or np.any(self._nu < 0) or np.any(self._radius <= 0) or np.any(self._dead_zone < 0):
            raise ValueError("sigma, nu and dead_zone must be >= 0 and radius > 0")
        self._leaks = bool(np.any(self._sigma > 0) or np.any(self._nu > 0))
        self._projects = bool(np.any(np.isfinite(self._radius)))
        self._robust = self._leaks or self._projects or bool(np.any(self._dead_zone > 0))
        if np.any(((self._sigma > 0) | (self._nu > 0) | np.isfinite(self._radius)) & self._algebraic):
            raise ValueError("robust modifications apply to the gradient law, not the algebraic one")
        self._rates: dict[float, FloatArray] = {}  # dt -> per-row dt·F⁻¹ of the gradient rows (diagonal F)
        self.theta: FloatArray | None = None
        self.compensator = compensator
        self.reads_state = compensator is not None

    @property
    def rows(self) -> int:
        return self.theta0.shape[0]

    def reset(self, batch: int, n_joints: int) -> None:
        if self.rows not in (1, batch):
            raise ValueError(f"a law of {self.rows} controller rows cannot run a batch of {batch}")
        self.theta = np.broadcast_to(self.theta0[:, None, :], (batch, n_joints, self.theta0.shape[1])).copy()
        if self.compensator is not None:
            self.compensator.reset(batch, n_joints)

    def normalised(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        """x = [e_n, ė_n] of shape (B, J, 2), clipped to [-1, 1] (Sec. 4.2.2's normalised universe)."""
        x = np.empty(np.shape(e) + (2,))
        np.divide(e, self.e_scale, out=x[..., 0])
        np.divide(e_dot, self.e_dot_scale, out=x[..., 1])
        return np.maximum(np.minimum(x, 1.0, out=x), -1.0, out=x)

    def regressor(self, x: FloatArray, f: FloatArray) -> FloatArray:
        """X of shape (B, J, 2M) for normalised inputs x (B, J, 2) and their stacked firing f (B, J, 2, M)."""
        phi = self.engine.weights(f, **self.params)
        return (x[..., :, None] * phi[..., None, :]).reshape(phi.shape[:-1] + (2 * phi.shape[-1],))

    def __call__(
        self, e: FloatArray, e_dot: FloatArray, dt: float, state: JointState | None = None
    ) -> tuple[FloatArray, Parts]:
        if self.theta is None:
            raise RuntimeError("call reset() before the first tick")
        u_pd = self.pd.kp * e + self.pd.kd * e_dot  # PD.torque, inline on the hot path
        x = self.normalised(e, e_dot)
        f = self.rule_base.firing(x)  # (B, J, 2, M): lower, upper
        f_lower, f_upper = f[..., 0, :], f[..., 1, :]
        parts = {"u_pd": u_pd, "e_n": x[..., 0], "e_dot_n": x[..., 1], "f_lower": f_lower, "f_upper": f_upper}
        if not self.engine.linear:
            y = self.engine.output(f_lower, f_upper, *self.rule_base.rule_outputs(x), **self.params)
        else:
            big_x = self.regressor(x, f)
            if self._any_adapts:
                parts["r"] = r = x[..., 1] + self.lam * x[..., 0]
                self._adapt(big_x, r, dt)
                parts["theta"] = self.theta  # replaced, never modified in place, so no copy is needed
            y = np.vecdot(big_x, self.theta)
        u_fuzzy = self.gain * y
        parts["u_fuzzy"] = u_fuzzy
        if self.compensator is None:
            return u_pd + u_fuzzy, parts
        if state is None:
            raise ValueError("a fuzzy-PD law with a compensator needs the joint state (state=JointState(...))")
        parts["u_e"] = u_e = self.compensator(e, e_dot, state, dt)
        return u_pd + u_fuzzy + u_e, parts

    def _adapt(self, big_x: FloatArray, r: FloatArray, dt: float) -> None:
        """Θ from X (B, J, 2M) and r (B, J) by each row's law and robust modification."""
        seen = dead_zoned(r, self._dead_zone) if self._robust else r
        xtr = big_x * seen[..., None]
        if self._any_shared:
            xtr = np.where(self._shared, xtr.sum(axis=-2, keepdims=True), xtr)
        if self._f_inv_diag is not None and not (self._any_algebraic or self._robust):  # the common case, folded
            rate = self._rates.get(dt)
            if rate is None:
                rate = self._rates[dt] = self._gradient * (dt * self._f_inv_diag)
            self.theta = self.theta + xtr * rate
            return
        step = self._times_f_inv(xtr)
        theta0 = self.theta0[:, None, :]
        if self._leaks:
            size = np.abs(r)
            if self._any_shared:
                size = np.where(self._shared[..., 0], size.sum(axis=-1, keepdims=True), size)
            step = step - self._times_f_inv((self._sigma + self._nu * size[..., None]) * (self.theta - theta0))
        moved = self.theta + self._gradient * (dt * step)
        if self._projects:
            moved = projected(moved, theta0, self._radius)
        self.theta = np.where(self._algebraic, step, moved) if self._any_algebraic else moved

    def _times_f_inv(self, v: FloatArray) -> FloatArray:
        """F⁻¹v for each row's F, v of shape (B, J, 2M)."""
        if self._f_inv_diag is not None:
            return v * self._f_inv_diag
        return np.matmul(v[..., None, :], self._f_inv_t)[..., 0, :]

    def row_parts(self, row: int) -> frozenset[str] | None:
        """Θ and r only for the rows that adapt."""
        if self._any_adapts and not self._adapts[row if self.rows > 1 else 0]:
            fixed = frozenset({"u_pd", "u_fuzzy", "e_n", "e_dot_n", "f_lower", "f_upper"})
            return fixed if self.compensator is None else fixed | {"u_e"}
        return None


def _per_row(value, rows: int, name: str) -> list:
    """One value for every row, or a list with one per row."""
    values = list(value) if isinstance(value, (list, tuple, np.ndarray)) else [value] * rows
    if len(values) != rows:
        raise ValueError(f"{name} must be one value or one per row ({rows}), got {len(values)}")
    return values


def _inverse_gains(f, rows: int, size: int) -> tuple[FloatArray | None, FloatArray | None]:
    """F⁻¹ per row: (rows, 1, size) diagonals if every F is diagonal, else (rows, 1, size, size) transposed."""
    matrices = []
    for g in _per_row(f, rows, "F") if isinstance(f, (list, tuple)) else [f] * rows:
        g = np.asarray(g, dtype=float)
        g = np.diag(np.broadcast_to(g, (size,))) if g.ndim <= 1 else g
        if g.shape != (size, size) or np.any(np.linalg.eigvalsh(0.5 * (g + g.T)) <= 0):
            raise ValueError(
                f"F must be a positive scalar, {size} diagonal entries or a {size}×{size} positive definite matrix"
            )
        matrices.append(np.linalg.inv(g))
    inverse = np.array(matrices)
    if all(np.array_equal(m, np.diag(np.diag(m))) for m in matrices):
        return np.diagonal(inverse, axis1=-2, axis2=-1)[:, None, :].copy(), None
    return None, np.swapaxes(inverse, -1, -2)[:, None]

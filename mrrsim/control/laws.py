"""Control laws of Sec. 4.2–4.4: PD, and PD + T1/IT2 TSK fuzzy with fixed or varying consequents.

Every law is batch-first: ``law(e, e_dot, dt)`` takes tracking errors of shape (B, J) (rad,
rad/s; B runs, J joints) and returns the joint-side torque τ (B, J) in N·m with a dict of its
components and internals, each an array with leading (B, J) or (B,) axes. State (the adapted
Θ) lives in attributes and :meth:`ControlLaw.reset` restores it.
"""

from __future__ import annotations

from typing import Literal, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mrrsim.fuzzy import ENGINES, FuzzySystem, RuleBase, macvicar_whelan_rule_base
from mrrsim.fuzzy.coverage import require_coverage
from mrrsim.fuzzy.macvicar_whelan import A1, A2, FOU_HALF_WIDTH

FloatArray = NDArray[np.float64]
Parts = dict[str, FloatArray]


class ControlLaw:
    """τ = law(e, ė): the interface every controller implements, mrrsim's or a user's."""

    def reset(self, batch: int, n_joints: int) -> None:
        """Prepare for ``batch`` runs of ``n_joints`` joints, restoring any initial state."""

    def __call__(self, e: FloatArray, e_dot: FloatArray, dt: float) -> tuple[FloatArray, Parts]:
        raise NotImplementedError


class PD(ControlLaw):
    """u_PD = Kp·e + Kd·ė per joint, the thesis's baseline (Sec. 4.4.1); Kp in N·m/rad, Kd in N·m·s/rad."""

    def __init__(self, kp: ArrayLike, kd: ArrayLike) -> None:
        self.kp = np.asarray(kp, dtype=float)
        self.kd = np.asarray(kd, dtype=float)

    def torque(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        return self.kp * e + self.kd * e_dot

    def __call__(self, e: FloatArray, e_dot: FloatArray, dt: float) -> tuple[FloatArray, Parts]:
        u = self.torque(e, e_dot)
        return u, {"u_pd": u}


class _FuzzyPD(ControlLaw):
    """What the fuzzy laws share: the PD part and the normalised inputs e_n, ė_n ∈ [-1, 1]."""

    def __init__(self, pd: PD, e_scale: ArrayLike, e_dot_scale: ArrayLike, gain: ArrayLike) -> None:
        self.pd = pd
        self.e_scale = np.asarray(e_scale, dtype=float)
        self.e_dot_scale = np.asarray(e_dot_scale, dtype=float)
        self.gain = np.asarray(gain, dtype=float)
        if np.any(self.e_scale <= 0) or np.any(self.e_dot_scale <= 0):
            raise ValueError("normalisation ranges must be > 0")

    def _normalised(self, e: FloatArray, e_dot: FloatArray) -> FloatArray:
        """x = [e_n, ė_n] of shape (B, J, 2), clipped to [-1, 1] (Sec. 4.2.2's normalised universe)."""
        x = np.empty(np.shape(e) + (2,))
        np.divide(e, self.e_scale, out=x[..., 0])
        np.divide(e_dot, self.e_dot_scale, out=x[..., 1])
        return np.maximum(np.minimum(x, 1.0, out=x), -1.0, out=x)


class FixedFuzzy(_FuzzyPD):
    """τ = u_PD + K_u·y(e_n, ė_n), y the 9-rule TSK controller with Table 4.2's consequents.

    With IT2 sets and the default engine this is (4.7): y = m Σf̲ⁱuⁱ/Σf̲ⁱ + n Σf̄ⁱuⁱ/Σf̄ⁱ. With T1
    sets the same formula has f̲ = f̄, so y = (m + n)·T1 output: the T1 consequents scaled by
    k = m + n, which keeps the two efforts comparable (Sec. 4.4.1). ``engine`` may name any
    engine of :mod:`mrrsim.fuzzy` (``km``, ``ekm``, ``wu_mendel``, …), to compare type
    reducers in closed loop; those without m and n ignore them.
    """

    def __init__(
        self,
        pd,
        sets,
        e_scale,
        e_dot_scale,
        gain,
        m,
        n,
        engine: str = "tsk5",
        fou: float = FOU_HALF_WIDTH,
        **engine_params: float,
    ):
        super().__init__(pd, e_scale, e_dot_scale, gain)
        self.sets = sets
        self.m, self.n = float(m), float(n)
        params = dict(engine_params)
        if ENGINES[engine].params == ("m", "n"):
            params.update(m=self.m, n=self.n)
        self.system = FuzzySystem(macvicar_whelan_rule_base(sets, fou=fou), engine, **params)

    def __call__(self, e: FloatArray, e_dot: FloatArray, dt: float) -> tuple[FloatArray, Parts]:
        u_pd, parts = self.pd(e, e_dot, dt)
        x = self._normalised(e, e_dot)
        inference = self.system.infer(x)
        u_fuzzy = self.gain * inference.y
        return u_pd + u_fuzzy, {
            **parts,
            "u_fuzzy": u_fuzzy,
            "e_n": x[..., 0],
            "e_dot_n": x[..., 1],
            "f_lower": inference.f_lower,
            "f_upper": inference.f_upper,
        }


class FuzzyPDGroup(_FuzzyPD):
    """Rows of PD + K_u·XΘ controllers (Sec. 4.3.3) evaluated together, one row per run.

    Row b has its own sets (``"it2"`` or ``"t1"``), gain K_u, Λ, adaptation, m and n (and the
    PD's Kp, Kd may be given per row, shape (rows, J)), so PD (K_u = 0), fixed (Θ held at Θ₀)
    and varying controllers of one experiment, or of many points of a sweep, advance in one
    vectorised call per tick. With Θ = Θ₀ from Table 4.2 the output is exactly the fixed
    controller's (4.7).

    Reading of the missing (4.28)–(4.29): with w̲ⁱ = f̲ⁱ/Σf̲ and w̄ⁱ = f̄ⁱ/Σf̄, a joint's row is
    X = [φⁱe_n]ᵢ ⊕ [φⁱė_n]ᵢ with φⁱ = m·w̲ⁱ + n·w̄ⁱ, so that X·Θ₀ is exactly (4.7). T1 sets give
    φⁱ = k·wⁱ. The filtered error is r = ė_n + Λe_n (4.10), in the same normalised units as X.

    ``adaptation`` per row:

    - ``"none"``: Θ = Θ₀ throughout (the fixed-parameter controller).
    - ``"gradient"``: Θ̇ = F⁻¹Xᵀr, integrated over each control period: the usual adaptive
      law, which starts from Table 4.2's parameters and adjusts them "in a real-time process"
      (Sec. 4.2.3). mrrsim's default.
    - ``"algebraic"``: Θ = F⁻¹Xᵀr each tick. This is (4.50) read literally, and what the
      derivation asks for when it sets Xᵀr − FΘ = 0 in (4.39); then u_fuzzy = XF⁻¹Xᵀr and Θ₀
      plays no part (Sec. 4.5 notes insensitivity to the initial parameters).

    ``shared`` per row: one Θ for all joints, as (4.25) prints it (Xᵀr then sums over
    joints; ``theta`` still reports it per joint, identical across joints), or one Θ per
    joint (False: decentralised, as "for each joint" in the text suggests).

    The compensator u_e of (4.22), an RBF network approximating V_m(q̇_d + Λe) (4.34), is
    omitted, as in the thesis's experiments (Sec. 4.4.1: its magnitude is small for the
    sinusoidal references used).
    """

    def __init__(
        self,
        pd: PD,
        sets: Sequence[Literal["it2", "t1"]],
        e_scale: ArrayLike,
        e_dot_scale: ArrayLike,
        gain: ArrayLike,
        m: ArrayLike,
        n: ArrayLike,
        f: ArrayLike,
        lam: ArrayLike,
        adaptation: Sequence[Literal["none", "gradient", "algebraic"]],
        shared: Sequence[bool],
        fou: float = FOU_HALF_WIDTH,
    ) -> None:
        super().__init__(pd, e_scale, e_dot_scale, gain)
        rows = len(sets)
        if not (len(adaptation) == len(shared) == rows >= 1):
            raise ValueError("sets, adaptation and shared need one entry per row")
        for law in adaptation:
            if law not in ("none", "gradient", "algebraic"):
                raise ValueError(f"adaptation law must be 'none', 'gradient' or 'algebraic', got {law!r}")
        self.sets = tuple(sets)
        self.rule_base = RuleBase.stack_rows([macvicar_whelan_rule_base(k, fou=fou) for k in sets])
        size = 2 * self.rule_base.n_rules
        f = np.asarray(f, dtype=float)
        f = np.diag(np.broadcast_to(f, (size,))) if f.ndim <= 1 else f
        if f.shape != (size, size) or np.any(np.linalg.eigvalsh(0.5 * (f + f.T)) <= 0):
            raise ValueError(
                f"F must be a positive scalar, {size} diagonal entries or a {size}×{size} positive definite matrix"
            )
        self.f_inv = np.linalg.inv(f)
        # F = f·I (the thesis's choice) needs no matrix product on the hot path.
        self._f_inv_scalar = (
            float(self.f_inv[0, 0]) if np.array_equal(self.f_inv, self.f_inv[0, 0] * np.eye(size)) else None
        )
        self.lam = np.asarray(lam, dtype=float)
        self.adaptation = tuple(adaptation)
        self._gradient = np.array([a == "gradient" for a in adaptation], dtype=float)[:, None, None]
        self._algebraic = np.array([a == "algebraic" for a in adaptation])[:, None, None]
        self._shared = np.array(shared, dtype=bool)[:, None, None]
        self._adapts = any(a != "none" for a in adaptation)
        self._any_shared, self._any_algebraic = bool(self._shared.any()), bool(self._algebraic.any())
        try:
            self.m, self.n = (np.broadcast_to(np.asarray(v, dtype=float), (rows,)).copy() for v in (m, n))
        except ValueError:
            raise ValueError(f"m and n must be one number or one per row ({rows})") from None
        # Against the (B, J, lower/upper, M) firing: one (m, n) per row.
        self._weights = np.stack([self.m, self.n], axis=-1)[:, None, :, None]
        self._rates: dict[float, FloatArray] = {}  # dt -> per-row dt·F⁻¹ of the gradient rows (F = f·I)
        self.theta0 = np.concatenate([A1, A2])
        self.theta: FloatArray | None = None

    @property
    def rows(self) -> int:
        return len(self.sets)

    def reset(self, batch: int, n_joints: int) -> None:
        if self.rows not in (1, batch):
            raise ValueError(f"a group of {self.rows} controller rows cannot run a batch of {batch}")
        self.theta = np.broadcast_to(self.theta0, (batch, n_joints, self.theta0.size)).copy()

    def regressor(self, x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(X, f̲, f̄): X of shape (B, J, 2M) for normalised inputs x of shape (B, J, 2)."""
        f = self.rule_base.firing(x)  # (B, J, 2, M): lower, upper
        totals = f.sum(axis=-1, keepdims=True)
        require_coverage(totals[..., 0, :], "lower")
        phi = np.add.reduce(f / totals * self._weights, axis=-2)  # m·w̲ + n·w̄
        big_x = (x[..., :, None] * phi[..., None, :]).reshape(phi.shape[:-1] + (2 * phi.shape[-1],))
        return big_x, f[..., 0, :], f[..., 1, :]

    def __call__(self, e: FloatArray, e_dot: FloatArray, dt: float) -> tuple[FloatArray, Parts]:
        if self.theta is None:
            raise RuntimeError("call reset() before the first tick")
        u_pd = self.pd.torque(e, e_dot)
        x = self._normalised(e, e_dot)
        big_x, f_lower, f_upper = self.regressor(x)
        r = x[..., 1] + self.lam * x[..., 0]
        if self._adapts:
            xtr = big_x * r[..., None]  # Xᵀr per joint: (B, J, 2M)
            if self._any_shared:
                xtr = np.where(self._shared, xtr.sum(axis=-2, keepdims=True), xtr)
            if self._f_inv_scalar is not None and not self._any_algebraic:  # the common case, folded
                rate = self._rates.get(dt)
                if rate is None:
                    rate = self._rates[dt] = self._gradient * (dt * self._f_inv_scalar)
                self.theta = self.theta + xtr * rate
            else:
                step = xtr * self._f_inv_scalar if self._f_inv_scalar is not None else xtr @ self.f_inv.T
                moved = self.theta + self._gradient * (dt * step)
                self.theta = np.where(self._algebraic, step, moved) if self._any_algebraic else moved
        u_fuzzy = self.gain * np.vecdot(big_x, self.theta)
        return u_pd + u_fuzzy, {
            "u_pd": u_pd,
            "u_fuzzy": u_fuzzy,
            "e_n": x[..., 0],
            "e_dot_n": x[..., 1],
            "r": r,
            "f_lower": f_lower,
            "f_upper": f_upper,
            "theta": self.theta,  # replaced, never modified in place, so no copy is needed
        }


class VaryingFuzzy(FuzzyPDGroup):
    """One varying-parameter controller: τ = u_PD + K_u·XΘ, Θ adapted from Table 4.2 (see
    :class:`FuzzyPDGroup` for the reading of X and the two laws)."""

    def __init__(
        self, pd, sets, e_scale, e_dot_scale, gain, m, n, f, lam, law="gradient", shared=False, fou=FOU_HALF_WIDTH
    ) -> None:
        if law not in ("gradient", "algebraic"):
            raise ValueError(f"adaptation law must be 'gradient' or 'algebraic', got {law!r}")
        super().__init__(pd, [sets], e_scale, e_dot_scale, gain, m, n, f, lam, [law], [shared], fou)

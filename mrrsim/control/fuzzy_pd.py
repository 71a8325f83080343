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

from mrrsim.control import kernels as ck
from mrrsim.control.compensator import RBFCompensator
from mrrsim.control.laws import FloatArray
from mrrsim.control.robust import active
from mrrsim.control.runner import KernelLaw
from mrrsim.control.workspace import Member, Workspace, broadcast_rows
from mrrsim.fuzzy import RuleBase, resolve_engine
from mrrsim.fuzzy.tnorm import resolve_tnorm
from mrrsim.fuzzy import kernels as fk

ADAPTATION_LAWS = ("none", "gradient", "algebraic")


class FuzzyPD(KernelLaw):
    """Rows of τ = u_PD + K_u·y(e_n, ė_n); see the module docstring for y, X, Θ and the laws.

    Gains and scales broadcast to (rows, J); every other parameter is one value for all rows or
    one per row. With a single row, the law runs any batch (every run with that row's parameters). Its tick is
    :func:`mrrsim.control.kernels.fuzzy_linear_tick` (engines linear in the rule outputs) or
    :func:`~mrrsim.control.kernels.fuzzy_reduced_tick` (type reducers); after :meth:`reset`,
    :attr:`workspace` holds every parameter per batch row, Θ (:attr:`theta`), Ŵ and the parts.

    Parameters
    ----------
    rule_bases
        One 9-rule base over (e_n, ė_n) per row, with first-order consequents without offsets (4.1),
        of any membership functions and t-norm of :mod:`mrrsim.fuzzy`.
    engine
        The inference engine, a name of :data:`~mrrsim.fuzzy.ENGINES`.
    kp, kd
        The PD gains Kp (N·m/rad) and Kd (N·m·s/rad) of u_PD = Kp·e + Kd·ė (4.23).
    gain
        K_u, the fuzzy term's gain, N·m per unit of y.
    e_scale, e_dot_scale
        The normalisation ranges of e (rad) and ė (rad/s): e_n = e/e_scale and ė_n = ė/e_dot_scale,
        clipped to [−1, 1].
    params
        The engine's parameters (``m`` and ``n``, or ``q``), each a number or one per row.
    lam
        Λ of the filtered error r = ė_n + Λe_n (4.24), in the normalised units.
    adaptation
        ``"none"`` (fixed consequents), ``"gradient"`` (Θ̇ = F⁻¹Xᵀr) or ``"algebraic"``
        (Θ = F⁻¹Xᵀr), the two readings of (4.50).
    shared
        Whether the joints share one Θ ((4.25)'s single Θ) instead of one per joint.
    f
        F of (4.50): a scalar f for F = f·I, an array of 2M diagonal entries or a 2M × 2M positive
        definite matrix, for every row, or a list with each row's F.
    sigma, nu, radius, dead_zone
        The gradient law's robust modifications (:mod:`mrrsim.control.robust`): σ-modification,
        e-modification, the projection's radius ‖Θ − Θ₀‖ ≤ M, and a dead zone on r; 0 (and an
        infinite radius) turn each off.
    compensator
        The RBF compensator u_e (4.22) added to τ, or None (the thesis's experiments).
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
        self.kp, self.kd = np.asarray(kp, dtype=float), np.asarray(kd, dtype=float)
        self.gain, self.lam = np.asarray(gain, dtype=float), np.asarray(lam, dtype=float)
        self.e_scale, self.e_dot_scale = np.asarray(e_scale, dtype=float), np.asarray(e_dot_scale, dtype=float)
        if np.any(self.e_scale <= 0) or np.any(self.e_dot_scale <= 0):
            raise ValueError("normalisation ranges must be > 0")
        self.engine = resolve_engine(engine)
        params = dict(params or {})
        if set(params) != set(self.engine.params):
            raise ValueError(f"engine {engine!r} takes parameters {list(self.engine.params)}, got {sorted(params)}")
        self.params = {k: np.array(_per_row(v, rows, k), dtype=float) for k, v in params.items()}
        self.rule_base = RuleBase.stack_rows(rule_bases)
        a = self.rule_base.consequents.coefficients  # (rows, M, 3)
        if a.shape[-1] != 3 or np.any(a[..., 0] != 0) or self.rule_base.consequents.is_interval:
            raise ValueError("the rule bases need crisp first-order consequents aⁱ₁e_n + aⁱ₂ė_n without offsets (4.1)")
        self.theta0 = np.swapaxes(a[..., 1:], -1, -2).reshape(rows, -1)  # [a¹₁ … aᴹ₁, a¹₂ … aᴹ₂]
        self.adaptation = tuple(_per_row(adaptation, rows, "adaptation"))
        for law in self.adaptation:
            if law not in ADAPTATION_LAWS:
                raise ValueError(f"adaptation law must be one of {ADAPTATION_LAWS}, got {law!r}")
        self.adapts = np.array([law != "none" for law in self.adaptation])
        if self.adapts.any() and not self.engine.linear:
            raise ValueError(f"engine {engine!r} is not linear in the consequents, so they cannot adapt")
        self.shared = np.array(_per_row(shared, rows, "shared"), dtype=bool)
        self.f_inverse = _inverse_gains(f, rows, self.theta0.shape[1])
        """F⁻¹ per row: (rows, 2M) diagonals if every F is diagonal, else (rows, 2M, 2M)."""
        self.sigma, self.nu, self.radius = (
            np.array(_per_row(v, rows, k), dtype=float) for k, v in (("sigma", sigma), ("nu", nu), ("radius", radius))
        )
        self.dead_zone = np.asarray(dead_zone, dtype=float)  # vs r (B, J)
        if np.any(self.sigma < 0) or np.any(self.nu < 0) or np.any(self.radius <= 0) or np.any(self.dead_zone < 0):
            raise ValueError("sigma, nu and dead_zone must be >= 0 and radius > 0")
        self._gradient = np.array([law == "gradient" for law in self.adaptation])
        self._algebraic = algebraic = np.array([law == "algebraic" for law in self.adaptation])
        if np.any(((self.sigma > 0) | (self.nu > 0) | np.isfinite(self.radius)) & algebraic):
            raise ValueError("robust modifications apply to the gradient law, not the algebraic one")
        self.compensator = compensator
        self.reads_state = compensator is not None
        self.workspace: Workspace | None = None

    @property
    def rows(self) -> int:
        """The law's rows: its own parameter sets."""
        return self.theta0.shape[0]

    @property
    def theta(self) -> FloatArray | None:
        """Θ (B, J, 2M) as the kernel adapts it, a view of the workspace; None before :meth:`reset`."""
        return None if self.workspace is None else self.workspace.view("theta")

    def reset(self, batch: int, n_joints: int) -> None:
        if self.rows not in (1, batch):
            raise ValueError(f"a law of {self.rows} controller rows cannot run a batch of {batch}")
        atoms, atom_inputs = self.rule_base.kernel_atoms()
        values, flags = self._values(batch, n_joints, atoms)
        comp = self.compensator
        if comp is not None:
            comp_values, comp_flags = comp.segments(batch, n_joints)
            values, flags = values | comp_values, flags | comp_flags
        sizes = (int(flags.get(k, 0)) for k in ("atoms", "rules", "joints", "pairs", "features"))
        values["scratch"] = np.zeros(sum(ck.scratch_sizes(*sizes)))
        self.workspace = space = Workspace(ck.FUZZY, values)
        rule_atoms = np.stack(self.rule_base.input_atoms).ravel()  # (input, lower/upper, rule)
        header = [int(flags.get(name, 0)) for name in ck.FUZZY_FLAGS]
        layout = np.array([*header, *space.offsets, *atom_inputs, *rule_atoms, *range(batch)], dtype=np.int64)
        if comp is not None:
            comp.workspace = space
        tick = ck.fuzzy_linear_tick if self.engine.linear else ck.fuzzy_reduced_tick
        parts = {k: space.view(k) for k in self._part_names()}
        self._packed([Member(np.arange(batch), tick, space.data, layout, parts)])

    def _part_names(self) -> list[str]:
        keys = ["u_pd", "e_n", "e_dot_n", "f_lower", "f_upper"]
        keys += ["r", "theta"] if self.adapts.any() else []
        return keys + ["u_fuzzy"] + (["u_e"] if self.compensator is not None else [])

    def _values(self, nb: int, j_n: int, atoms: FloatArray) -> tuple[dict, dict]:
        """The segments of :data:`~mrrsim.control.kernels.FUZZY` (every parameter broadcast to nb
        rows, Θ = Θ₀, zeroed parts; ``atoms`` the rule base's packed atoms) and the header's flags,
        without the compensator's."""
        code, engine_params = self.engine.kernel
        p, p_prime = engine_params(self.params)
        a = self.rule_base.consequents.coefficients  # (rows, M, 3)
        m_n, two_m = a.shape[-2], self.theta0.shape[1]
        per_joint = {k: broadcast_rows(v, nb, (j_n,)) for k, v in (
            ("kp", self.kp), ("kd", self.kd), ("gain", self.gain), ("e_scale", self.e_scale),
            ("e_dot_scale", self.e_dot_scale), ("lam", self.lam), ("dead_zone", self.dead_zone),
        )}  # fmt: skip
        algebraic, gradient = self._algebraic, self._gradient
        per_row = {k: broadcast_rows(np.reshape(v, (-1,)), nb, ()) for k, v in (
            ("p", p), ("p_prime", p_prime), ("gradient", gradient), ("algebraic", algebraic),
            ("shared", self.shared), ("sigma", self.sigma), ("nu", self.nu), ("radius", self.radius),
        )}  # fmt: skip
        parts = {"u_pd": (j_n,), "e_n": (j_n,), "e_dot_n": (j_n,), "f_lower": (j_n, m_n), "f_upper": (j_n, m_n)}
        parts |= {"r": (j_n,), "u_fuzzy": (j_n,), "u_e": (j_n,)}
        values = {
            **per_joint,
            **per_row,
            "atoms": broadcast_rows(atoms, nb, atoms.shape[-2:]),
            "a1": broadcast_rows(a[..., 1], nb, (m_n,)),
            "a2": broadcast_rows(a[..., 2], nb, (m_n,)),
            "theta0": broadcast_rows(self.theta0, nb, (two_m,)),
            "f_inv": broadcast_rows(self.f_inverse, nb, self.f_inverse.shape[1:]),
            "theta": np.broadcast_to(broadcast_rows(self.theta0, nb, (two_m,))[:, None, :], (nb, j_n, two_m)),
            **{k: np.zeros((nb, *shape)) for k, shape in parts.items()},
        }
        diagonal = self.f_inverse.ndim == 2
        leaks, projects, dead = active(self.sigma, self.nu, self.radius, self.dead_zone)
        robust = leaks or projects or dead
        flags = dict(
            rows=nb, joints=j_n, rules=m_n, engine=code, minimum=resolve_tnorm(self.rule_base.tnorm) is np.minimum,
            atoms=atoms.shape[-2], adapts=self.adapts.any(), folded=diagonal and not (algebraic.any() or robust),
            leaks=leaks, projects=projects, diagonal=diagonal, robust=robust, algebraic=algebraic.any(),
            shared=self.shared.any(), compensated=self.compensator is not None,
            trapezoids=bool(np.all(atoms[..., 0] == fk.TRAPEZOID)),
        )  # fmt: skip
        return values, flags

    def row_parts(self, row: int) -> frozenset[str] | None:
        """Θ and r only for the rows that adapt.

        Parameters
        ----------
        row
            A batch row.
        """
        if self.adapts.any() and not self.adapts[row if self.rows > 1 else 0]:
            fixed = frozenset({"u_pd", "u_fuzzy", "e_n", "e_dot_n", "f_lower", "f_upper"})
            return fixed if self.compensator is None else fixed | {"u_e"}
        return None


def _per_row(value, rows: int, name: str) -> list:
    """One value for every row, or a list with one per row."""
    values = list(value) if isinstance(value, (list, tuple, np.ndarray)) else [value] * rows
    if len(values) != rows:
        raise ValueError(f"{name} must be one value or one per row ({rows}), got {len(values)}")
    return values


def _inverse_gains(f, rows: int, size: int) -> FloatArray:
    """F⁻¹ per row: (rows, size) diagonals if every F is diagonal, else (rows, size, size) transposed."""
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
        return np.diagonal(inverse, axis1=-2, axis2=-1).copy()
    return np.swapaxes(inverse, -1, -2).copy()

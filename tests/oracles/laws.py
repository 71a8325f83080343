"""The control laws in NumPy: the oracle that mrrsim's kernels (mrrsim.control.kernels) are held to.

Each is written from the equations, batched over (B, J) with NumPy, and shares no code with the
kernels: it reads a law's configured parameters (the public attributes of mrrsim's PD, FuzzyPD and
RBFCompensator, as ``experiment.build`` made them) and evaluates memberships, firing and engines
through the fuzzy core's batched NumPy functions. The equations are cited in mrrsim's modules.
"""

from __future__ import annotations

import numpy as np

from mrrsim.control import FuzzyPD, JointLaw, Stack
from mrrsim.control.pd import PD


def dead_zoned(r, width):
    """r_δ = sign(r)·max(|r| − δ, 0)."""
    return np.sign(r) * np.maximum(np.abs(r) - width, 0.0)


def projected(theta, theta0, radius, axis=-1):
    """Θ put back on the ball ‖Θ − Θ₀‖ ≤ M (the norm over ``axis``) where it left it."""
    drift = theta - theta0
    norm = np.linalg.norm(drift, axis=axis, keepdims=True)
    outside = norm > radius
    scale = np.where(outside, radius, 1.0) / np.where(outside, norm, 1.0)
    return np.where(outside, theta0 + drift * scale, theta)


class RateOracle:
    """The filtered backward difference: y_k = y_{k−1} + α((q_k − q_{k−1})/T − y_{k−1}); the first
    call returns the initial rate."""

    def __init__(self, alpha: float, period: float, q, rate) -> None:
        self.alpha, self.period = alpha, period
        self.previous, self.rate, self.fresh = np.array(q, dtype=float), np.array(rate, dtype=float), True

    def __call__(self, q):
        if self.fresh:
            self.fresh = False
            self.previous = np.array(q, dtype=float)
            return self.rate.copy()
        difference = (q - self.previous) / self.period
        self.previous = np.array(q, dtype=float)
        self.rate = self.rate + self.alpha * (difference - self.rate)
        return self.rate


class PDOracle:
    """u_PD = Kp·e + Kd·ė (4.23)."""

    reads_state = False

    def __init__(self, law: PD) -> None:
        self.kp, self.kd = law.kp, law.kd

    def __call__(self, e, e_dot, dt, state=None):
        u = self.kp * e + self.kd * e_dot
        return u, {"u_pd": u}


class CompensatorOracle:
    """u_e = Ŵᵀψ(q, q̇, q̇_d + Λe) after one Euler step of Ŵ̇ = γ(ψr_δᵀ − (σ + ν‖r‖)Ŵ), projected on ‖Ŵ‖_F ≤ M."""

    def __init__(self, comp, batch: int, n_joints: int) -> None:
        self.basis, self.lam, self.dead_zone = comp.basis, comp.lam, comp.dead_zone
        self.gain, self.sigma, self.nu, self.width = comp.gain, comp.sigma, comp.nu, comp.width
        self.radius = comp.radius[..., None]
        self.weights = np.zeros((batch, comp.basis.size, n_joints))

    def __call__(self, e, e_dot, state, dt):
        w = state.qd_d + self.lam * e
        r = e_dot + self.lam * e
        psi = self.basis.features(state.q, state.qd, w, self.width)
        step = psi[:, :, None] * dead_zoned(r, self.dead_zone)[:, None, :]
        size = np.linalg.norm(r, axis=-1, keepdims=True)
        step = step - (self.sigma + self.nu * size)[..., None] * self.weights
        moved = self.weights + (dt * self.gain)[..., None] * step
        self.weights = projected(moved, 0.0, self.radius, axis=(-2, -1))
        return np.matmul(psi[:, None, :], self.weights)[:, 0, :]


class FuzzyPDOracle:
    """τ = u_PD + K_u·y(e_n, ė_n) (+ u_e) with each row's adaptation of Θ (4.50), robust modifications
    (σ, ν, projection, dead zone), shared or per-joint Θ, gradient or algebraic law."""

    def __init__(self, law: FuzzyPD, batch: int, n_joints: int) -> None:
        self.law = law
        rows = law.rows
        self.params = {k: v[:, None] for k, v in law.params.items()}
        self.gradient = np.array([a == "gradient" for a in law.adaptation], dtype=float)[:, None, None]
        self.algebraic = np.array([a == "algebraic" for a in law.adaptation])[:, None, None]
        self.shared = law.shared[:, None, None]
        self.sigma, self.nu, self.radius = (v.reshape(rows, 1, 1) for v in (law.sigma, law.nu, law.radius))
        self.theta = np.broadcast_to(law.theta0[:, None, :], (batch, n_joints, law.theta0.shape[1])).copy()
        self.compensator = None if law.compensator is None else CompensatorOracle(law.compensator, batch, n_joints)
        self.reads_state = law.reads_state

    def _f_inv(self, v):
        f_inv = self.law.f_inverse
        return v * f_inv[:, None, :] if f_inv.ndim == 2 else np.matmul(v[..., None, :], f_inv[:, None])[..., 0, :]

    def __call__(self, e, e_dot, dt, state=None):
        law = self.law
        u_pd = law.kp * e + law.kd * e_dot
        x = np.stack([e / law.e_scale, e_dot / law.e_dot_scale], axis=-1).clip(-1.0, 1.0)
        f = law.rule_base.firing(x)
        f_lower, f_upper = f[..., 0, :], f[..., 1, :]
        parts = {"u_pd": u_pd, "e_n": x[..., 0], "e_dot_n": x[..., 1], "f_lower": f_lower, "f_upper": f_upper}
        if not law.engine.linear:
            y = law.engine.output(f_lower, f_upper, *law.rule_base.rule_outputs(x), **self.params)
        else:
            phi = law.engine.weights(f, **self.params)
            big_x = np.concatenate([x[..., :1] * phi, x[..., 1:] * phi], axis=-1)
            if law.adapts.any():
                parts["r"] = r = x[..., 1] + law.lam * x[..., 0]
                self._adapt(big_x, r, dt)
                parts["theta"] = self.theta
            y = np.einsum("...k,...k->...", big_x, self.theta)
        parts["u_fuzzy"] = u_fuzzy = law.gain * y
        if self.compensator is None:
            return u_pd + u_fuzzy, parts
        parts["u_e"] = u_e = self.compensator(e, e_dot, state, dt)
        return u_pd + u_fuzzy + u_e, parts

    def _adapt(self, big_x, r, dt):
        law = self.law
        xtr = big_x * dead_zoned(r, law.dead_zone)[..., None]
        xtr = np.where(self.shared, xtr.sum(axis=-2, keepdims=True), xtr)
        size = np.where(self.shared[..., 0], np.abs(r).sum(axis=-1, keepdims=True), np.abs(r))
        theta0 = law.theta0[:, None, :]
        step = self._f_inv(xtr) - self._f_inv((self.sigma + self.nu * size[..., None]) * (self.theta - theta0))
        moved = projected(self.theta + self.gradient * (dt * step), theta0, self.radius)
        self.theta = np.where(self.algebraic, step, moved)


class JointLawOracle:
    """The joint-space baselines (mrrsim.control.baseline), from their equations: PID with the
    integral clamped at |Ki·∫e| ≤ its bound; PD + g + F_c·tanh(v/v₀) + b·v; computed torque
    M(q̈_d + Kd·ė + Kp·e) + c + g (+ friction); sliding mode Kp·e + Kd·ė + K·sat(s/φ), or through the
    model M(q̈_d + λė + K·sat(s/φ)) + c + g (+ friction) + Kp·e + Kd·ė."""

    def __init__(self, law: JointLaw, batch: int, n_joints: int) -> None:
        self.kind, self.flags = law.kind, law.flags
        self.p = {k: np.broadcast_to(v if v.ndim == 2 else v.reshape((1,) * (2 - v.ndim) + v.shape), (batch, n_joints))
                  for k, v in law.params.items()}  # fmt: skip
        self.integral = np.zeros((batch, n_joints))
        self.reads_state = law.reads_state

    def __call__(self, e, e_dot, dt, state=None):
        p, flags = self.p, self.flags
        mass_times = lambda v: np.einsum("bjk,bk->bj", state.mass, v)  # noqa: E731
        u_pd = p["kp"] * e + p["kd"] * e_dot
        u_model = np.zeros_like(e)
        if flags["friction"]:
            v = state.qd if flags["estimate"] else state.qd_d
            u_model = state.friction[..., 0] * np.tanh(v / p["smoothing"]) + state.friction[..., 1] * v
        if flags["gravity"]:
            u_model = u_model + state.gravity
        if self.kind == "pid":
            bound = p["i_limit"] / p["ki"]
            self.integral = np.clip(self.integral + e * dt, -bound, bound)
            u_i = p["ki"] * self.integral
            return u_pd + u_i, {"u_pd": u_pd, "u_i": u_i}
        if self.kind == "pd_model":
            return u_pd + u_model, {"u_pd": u_pd, "u_model": u_model}
        if self.kind == "computed_torque":
            u_pd, u_model = mass_times(u_pd), u_model + mass_times(state.qdd_d) + state.bias
            return u_pd + u_model, {"u_pd": u_pd, "u_model": u_model}
        s = e_dot + p["slope"] * e
        u_s = p["switching"] * np.clip(s / p["layer"], -1.0, 1.0)
        parts = {"u_pd": u_pd, "s": s}
        if flags["inertial"]:
            u_s = mass_times(u_s)
            u_model = u_model + mass_times(state.qdd_d + p["slope"] * e_dot) + state.bias
            parts["u_model"] = u_model
        return u_pd + u_s + u_model, {**parts, "u_s": u_s}


def oracle(law, batch: int, n_joints: int):
    """The NumPy oracle of a law mrrsim built (reset for ``batch`` rows): PD, a joint-space baseline,
    FuzzyPD, or a Stack of them."""
    if isinstance(law, Stack):
        return StackOracle(law, n_joints)
    if isinstance(law, JointLaw):
        return JointLawOracle(law, batch, n_joints)
    return PDOracle(law) if isinstance(law, PD) else FuzzyPDOracle(law, batch, n_joints)


class StackOracle:
    """Each member's oracle on its rows."""

    def __init__(self, law: Stack, n_joints: int) -> None:
        self.members = [(oracle(m, rows.size, n_joints), rows) for m, rows in zip(law.laws, law.index)]
        self.reads_state = law.reads_state

    def __call__(self, e, e_dot, dt, state=None):
        tau, parts = np.empty_like(e), {}
        for law, rows in self.members:
            sub = None if state is None else state.rows(rows)
            tau[rows], own = law(e[rows], e_dot[rows], dt, sub)
            for key, value in own.items():
                parts.setdefault(key, np.full((e.shape[0],) + np.shape(value)[1:], np.nan))[rows] = value
        return tau, parts

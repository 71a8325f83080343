"""The control laws' kernels (numba): reference, rate estimate, errors and a law's rows, fused into
one call per law per tick. These are the laws: :class:`~mrrsim.control.pd.PD`,
:class:`~mrrsim.control.fuzzy_pd.FuzzyPD` with its robust modifications and its compensator u_e
pack their parameters into a workspace (:mod:`mrrsim.control.workspace`) and run here, called per
tick by a :class:`~mrrsim.control.tracking.TrackingController` or on given errors.

Each law kernel is called ``kernel(t, q, mode, tracking, tracking_layout, values, layout)``:

- ``tracking``/``tracking_layout``: the controller's floats and their layout (:data:`TRACK`): the
  reference's components, the rate estimator's state, and per batch row the series the controller
  reports (q_d, q̇_d, e, ė, q̇_est, τ, and the q and q̇_d a state-reading law sees);
- ``values``/``layout``: the law's (:data:`PD` or :data:`FUZZY`): its parameters per row, its state
  (Θ, Ŵ) and its parts, one flat float64 array with the offsets of its segments in ``layout``,
  behind a header of sizes and flags, then the batch rows the law computes;
- ``mode`` :data:`TRACKED`: q is the measured angles (B, J) at time t, and the kernel first does
  the controller's own work for its rows (q_d(t), q̇_d(t) of a
  :class:`~mrrsim.control.reference.MultiSine` or as given in ``tracking``, the rate estimate of
  :class:`~mrrsim.control.rate.RateEstimator`, e and ė (4.9)); :data:`GIVEN`: e, ė and the state
  are already in ``tracking`` (a law called on its own).

The equations are cited in the laws' modules. A kernel returns 0, or 1 + the flat (row, joint)
index where the lower firing strengths all vanish (raised as a :class:`~mrrsim.fuzzy.CoverageError`).
The NumPy formulations the tests hold these to, within 1e-12, are in ``tests/oracles/laws.py``.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numba
import numpy as np

# Every named index of the workspaces (TRACK_*, REF … FRICTION, PERIOD … RATE_SV, PD_*, JL_*, KIND_*, the fuzzy
# law's header flags N_ROWS … TRAPEZOIDS and its segments KP … SCRATCH, TABLES, ATOM_WIDTH) and the
# segment names TRACK, PD, JOINT, FUZZY, FUZZY_FLAGS, declared once in mrrsim.control.layout.
from mrrsim.control.layout import *  # noqa: F403
from mrrsim.fuzzy import kernels as fk

TRACKED, GIVEN = 0, 1
"""The kernels' modes: q measured (the controller's own work first), or the errors given."""

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")

Law = namedtuple("Law", ["tracking", "tracking_layout", "values", "layout"])
"""A law's arrays in a tick: the controller's floats and their layout, the law's floats and theirs."""
Firing = namedtuple("Firing", ["atom_input", "rule_atoms", "mu", "f_lower", "f_upper"])
"""The firing's tables (each atom's input, each rule's atoms) and its scratch (μ, f̲, f̄)."""
Adaptation = namedtuple("Adaptation", ["x_big", "r", "seen", "xtr", "work"])
"""A row's X (J, 2M) and r (J), and the adaptation's scratch: the r it sees (J), X·r (J, 2M), work (3, 2M)."""


@_jit
def scratch_sizes(atoms: int, rules: int, joints: int, pairs: int, features: int):
    """The sizes of the tick's scratch, in the order :func:`_scratch` carves them: μ (atoms), f̲, f̄,
    φ, y (M each), 4 floats, X and a step (J, 2M each), r and the r seen (J each), 3 × 2M for the
    adaptation, then the compensator's (4J + pairs + features). The law allocates their sum."""
    two_jm = 2 * joints * rules
    return (
        atoms,
        rules,
        rules,
        rules,
        rules,
        4,
        two_jm,
        two_jm,
        joints,
        joints,
        6 * rules,
        4 * joints + pairs + features,
    )


@_jit
def _part(values, base: int, sizes, i: int):
    """Scratch part i: ``sizes[i]`` floats after the parts before it, from values[base]."""
    at = base
    for k in range(i):
        at += sizes[k]
    return values[at : at + sizes[i]]


@_jit
def _scratch(values, layout):
    """The tick's scratch (:func:`scratch_sizes`), carved from the workspace, X, the step and the
    adaptation's work shaped (J, 2M), (J, 2M) and (3, 2M)."""
    m_n, j_n = layout[N_RULES], layout[N_JOINTS]
    sizes = scratch_sizes(layout[N_ATOMS], m_n, j_n, layout[N_PAIRS], layout[N_FEATURES])
    base, shape = layout[SCRATCH], (j_n, 2 * m_n)
    mu, f_lower, f_upper = _part(values, base, sizes, 0), _part(values, base, sizes, 1), _part(values, base, sizes, 2)
    phi, y, four = _part(values, base, sizes, 3), _part(values, base, sizes, 4), _part(values, base, sizes, 5)
    x_big, step = _part(values, base, sizes, 6).reshape(shape), _part(values, base, sizes, 7).reshape(shape)
    r, seen, work = (
        _part(values, base, sizes, 8),
        _part(values, base, sizes, 9),
        _part(values, base, sizes, 10).reshape((3, 2 * m_n)),
    )
    return mu, f_lower, f_upper, phi, y, four, x_big, step, r, seen, work, _part(values, base, sizes, 11)


@_jit
def track(t: float, q, mode: int, tracking, tracking_layout, rows) -> None:
    """The controller's own work for batch rows ``rows``: q_d, q̇_d, q̇_est, e, ė (or nothing in GIVEN mode)."""
    if mode == GIVEN:
        return
    j_n, k_n = tracking_layout[TRACK_JOINTS], tracking_layout[TRACK_COMPONENTS]
    ref_at, qd_at, qdd_at = tracking_layout[REF], tracking_layout[Q_D], tracking_layout[QD_D]
    acc_at = tracking_layout[QDD_D]
    if k_n > 0:  # a MultiSine: offset + Σ A sin(ωt + φ), Σ Aω cos(ωt + φ), −Σ Aω·ω sin(ωt + φ)
        size = k_n * j_n
        for j in range(j_n):
            s = c = a = 0.0
            for k in range(k_n):
                at = k * j_n + j
                arg = tracking[ref_at + size + at] * t + tracking[ref_at + 2 * size + at]
                sin_arg = math.sin(arg)
                if k == 0:
                    s, c = tracking[ref_at + at] * sin_arg, tracking[ref_at + 3 * size + at] * math.cos(arg)
                    a = -(tracking[ref_at + 3 * size + at] * tracking[ref_at + size + at]) * sin_arg
                else:
                    s += tracking[ref_at + at] * sin_arg
                    c += tracking[ref_at + 3 * size + at] * math.cos(arg)
                    a -= (tracking[ref_at + 3 * size + at] * tracking[ref_at + size + at]) * sin_arg
            tracking[qd_at + j] = tracking[ref_at + 4 * size + j] + s
            tracking[qdd_at + j] = c
            tracking[acc_at + j] = a
    fresh = tracking_layout[TRACK_FRESH] != 0
    state_at, rate_at, e_at, ed_at, est_at = (
        tracking_layout[RATE_STATE],
        tracking_layout[RATE],
        tracking_layout[E],
        tracking_layout[E_DOT],
        tracking_layout[QD_EST],
    )
    q_at, qddr_at, accr_at = tracking_layout[Q], tracking_layout[QD_D_ROWS], tracking_layout[QDD_D_ROWS]
    for g in rows:
        for j in range(j_n):
            at = g * j_n + j
            qm = q[g, j]
            s0 = state_at + 3 * at
            if fresh:  # the assumed rate stands; the state starts from it and the angle
                for i in range(3):
                    tracking[s0 + i] = tracking[RATE_SQ + i] * qm + tracking[RATE_SV + i] * tracking[rate_at + at]
            else:  # q̇̂ = C·x + D·q, then x = A·x + B·q (mrrsim.control.rate)
                x0, x1, x2 = tracking[s0], tracking[s0 + 1], tracking[s0 + 2]
                tracking[rate_at + at] = (
                    tracking[RATE_C] * x0
                    + tracking[RATE_C + 1] * x1
                    + tracking[RATE_C + 2] * x2
                    + tracking[RATE_D] * qm
                )
                for i in range(3):
                    tracking[s0 + i] = (
                        tracking[RATE_A + 3 * i] * x0
                        + tracking[RATE_A + 3 * i + 1] * x1
                        + tracking[RATE_A + 3 * i + 2] * x2
                    ) + tracking[RATE_B + i] * qm
            tracking[est_at + at] = tracking[rate_at + at]
            tracking[e_at + at] = tracking[qd_at + j] - qm
            tracking[ed_at + at] = tracking[qdd_at + j] - tracking[rate_at + at]
            tracking[q_at + at] = qm
            tracking[qddr_at + at] = tracking[qdd_at + j]
            tracking[accr_at + at] = tracking[acc_at + j]


@_jit
def pd_tick(t: float, q, mode: int, tracking, tracking_layout, values, layout) -> int:
    """u_PD = Kp·e + Kd·ė (4.23) for the law's rows; τ = u_PD."""
    nb, j_n = layout[PD_ROWS], layout[PD_JOINTS]
    rows = layout[PD_HEAD + len(PD) : PD_HEAD + len(PD) + nb]
    track(t, q, mode, tracking, tracking_layout, rows)
    e_at, ed_at, tau_at = tracking_layout[E], tracking_layout[E_DOT], tracking_layout[TAU]
    for r in range(nb):
        g = rows[r]
        for j in range(j_n):
            at, own = g * j_n + j, r * j_n + j
            u = values[layout[PD_KP] + own] * tracking[e_at + at] + values[layout[PD_KD] + own] * tracking[ed_at + at]
            values[layout[PD_U] + own] = u
            tracking[tau_at + at] = u
    return 0


@_jit
def _friction(r: int, g: int, j: int, tracking, tracking_layout, values, layout) -> float:
    """The friction model's torque F_c·tanh(v/v₀) + b·v at row r's joint j (batch row g), v the
    reference's q̇_d or the estimate q̂̇ as the law's flag says; 0 without the friction flag."""
    if layout[JL_FRICTION] == 0:
        return 0.0
    j_n = layout[JL_JOINTS]
    at = g * j_n + j
    estimate = layout[JL_FRICTION_ESTIMATE] != 0
    v = tracking[tracking_layout[QD_EST if estimate else QD_D_ROWS] + at]
    coulomb, viscous = tracking[tracking_layout[FRICTION] + 2 * at], tracking[tracking_layout[FRICTION] + 2 * at + 1]
    return coulomb * math.tanh(v / values[layout[JL_SMOOTHING] + r * j_n + j]) + viscous * v


@_jit
def _mass_times(g: int, j: int, j_n: int, tracking, tracking_layout, vector, at: int) -> float:
    """Row j of M(q̂)·v for batch row g, v = vector[at : at + J]."""
    base, total = tracking_layout[MASS] + (g * j_n + j) * j_n, 0.0
    for k in range(j_n):
        total += tracking[base + k] * vector[at + k]
    return total


@_jit
def joint_tick(t: float, q, mode: int, tracking, tracking_layout, values, layout) -> int:
    """The joint-space baselines (:mod:`mrrsim.control.baseline`) for the law's rows, τ = u_pd + u_i +
    u_s + u_model: PID with a clamped integral; PD with g(q̂) and the friction model added; computed
    torque M(q̂)(q̈_d + Kd·ė + Kp·e) + c + g (+ friction); a sliding mode on s = ė + λe with the
    boundary layer φ, K·sat(s/φ) added to a PD, or acting through the model,
    M(q̂)(q̈_d + λė + K·sat(s/φ)) + c + g (+ friction) + PD."""
    nb, j_n, kind = layout[JL_ROWS], layout[JL_JOINTS], layout[JL_KIND]
    rows = layout[JL_HEAD + len(JOINT) : JL_HEAD + len(JOINT) + nb]
    track(t, q, mode, tracking, tracking_layout, rows)
    e_at, ed_at, tau_at, acc_at = tracking_layout[E], tracking_layout[E_DOT], tracking_layout[TAU], tracking_layout[QDD_D_ROWS]
    inertial, dt, scratch = layout[JL_INERTIAL] != 0, tracking[PERIOD], layout[JL_SCRATCH]
    for r in range(nb):
        g = rows[r]
        for j in range(j_n):  # the per-joint terms; an inertial law's acceleration into the scratch
            at, own = g * j_n + j, r * j_n + j
            e, e_dot = tracking[e_at + at], tracking[ed_at + at]
            u_pd = values[layout[JL_KP] + own] * e + values[layout[JL_KD] + own] * e_dot
            u_i = u_s = s = 0.0
            if kind == KIND_PID:  # ∫e dt held within |Ki·∫e| ≤ the bound (anti-windup)
                bound = values[layout[JL_I_LIMIT] + own] / values[layout[JL_KI] + own]
                integral = max(min(values[layout[JL_INTEGRAL] + own] + e * dt, bound), -bound)
                values[layout[JL_INTEGRAL] + own] = integral
                u_i = values[layout[JL_KI] + own] * integral
            if kind == KIND_SLIDING_MODE:
                s = e_dot + values[layout[JL_SLOPE] + own] * e
                u_s = values[layout[JL_SWITCHING] + own] * max(min(s / values[layout[JL_LAYER] + own], 1.0), -1.0)
            friction = _friction(r, g, j, tracking, tracking_layout, values, layout)
            u_model = friction
            if layout[JL_GRAVITY] != 0:
                u_model += tracking[tracking_layout[GRAVITY] + at]
            if kind == KIND_COMPUTED_TORQUE:  # the PD acts on the acceleration: scratch = PD, then q̈_d
                values[scratch + j], values[scratch + j_n + j] = u_pd, tracking[acc_at + at]
            elif inertial:  # the sliding mode through the model: scratch = K·sat, then q̈_d + λė
                values[scratch + j] = u_s
                values[scratch + j_n + j] = tracking[acc_at + at] + values[layout[JL_SLOPE] + own] * e_dot
            values[layout[JL_U_PD] + own], values[layout[JL_U_I] + own] = u_pd, u_i
            values[layout[JL_U_S] + own], values[layout[JL_U_MODEL] + own], values[layout[JL_S] + own] = u_s, u_model, s
        if inertial:
            for j in range(j_n):
                own = r * j_n + j
                feedforward = _mass_times(g, j, j_n, tracking, tracking_layout, values, scratch + j_n)
                through = _mass_times(g, j, j_n, tracking, tracking_layout, values, scratch)
                values[layout[JL_U_MODEL] + own] += feedforward + tracking[tracking_layout[BIAS] + g * j_n + j]
                if kind == KIND_COMPUTED_TORQUE:
                    values[layout[JL_U_PD] + own] = through
                else:
                    values[layout[JL_U_S] + own] = through
        for j in range(j_n):
            own = r * j_n + j
            tracking[tau_at + g * j_n + j] = (
                values[layout[JL_U_PD] + own] + values[layout[JL_U_I] + own]
            ) + (values[layout[JL_U_S] + own] + values[layout[JL_U_MODEL] + own])
    return 0


@_jit
def _dead_zoned(r: float, width: float) -> float:
    """r_δ = sign(r)·max(|r| − δ, 0): what the law sees of r through a dead zone of width δ (robust)."""
    return np.sign(r) * max(abs(r) - width, 0.0)


@_jit
def _tables(layout):
    """The law's atoms' inputs, its rules' atoms (input, bound, rule) and its batch rows, from ``layout``."""
    n_atoms, m_n, nb = layout[N_ATOMS], layout[N_RULES], layout[N_ROWS]
    start = TABLES + n_atoms + 4 * m_n
    return layout[TABLES : TABLES + n_atoms], layout[TABLES + n_atoms : start], layout[start : start + nb]


@_jit
def _begin(t: float, q, mode: int, tracking, tracking_layout, values, layout):
    """What both fuzzy ticks start with: the tables, the controller's own work for the law's rows
    (:func:`track`) and the tick's scratch."""
    atom_input, rule_atoms, rows = _tables(layout)
    track(t, q, mode, tracking, tracking_layout, rows)
    return atom_input, rule_atoms, rows, _scratch(values, layout)


@_jit
def _fire(b: int, g: int, j: int, law: Law, firing: Firing) -> bool:
    """Row b's joint j (batch row g): u_PD (4.23), e_n and ė_n clipped to [-1, 1], the rules' firing
    (f̲, f̄) into ``firing``'s ``f_lower``/``f_upper``, all recorded as parts; whether Σf̲ covers the input."""
    tracking, tracking_layout, values, layout = law
    atom_input, rule_atoms, mu, f_lower, f_upper = firing
    j_n, m_n, n_atoms = layout[N_JOINTS], layout[N_RULES], layout[N_ATOMS]
    at, own = g * j_n + j, b * j_n + j
    e, e_dot = tracking[tracking_layout[E] + at], tracking[tracking_layout[E_DOT] + at]
    values[layout[U_PD] + own] = values[layout[KP] + own] * e + values[layout[KD] + own] * e_dot
    x0 = max(min(e / values[layout[E_SCALE] + own], 1.0), -1.0)
    x1 = max(min(e_dot / values[layout[E_DOT_SCALE] + own], 1.0), -1.0)
    values[layout[E_N] + own], values[layout[E_DOT_N] + own] = x0, x1
    trapezoids = layout[TRAPEZOIDS] != 0  # the shipped sets: the small function inlines, the general one does not
    for a in range(n_atoms):
        p = layout[ATOMS] + (b * n_atoms + a) * ATOM_WIDTH
        x = x0 if atom_input[a] == 0 else x1
        if trapezoids:
            mu[a] = fk.trapezoid(x, values[p + 1], values[p + 2], values[p + 3], values[p + 4], values[p + 5])
        else:
            mu[a] = fk.membership(x, int(values[p]), values, p + 1)
    minimum = layout[MINIMUM_TNORM] != 0
    for i in range(m_n):
        lo, up = mu[rule_atoms[i]], mu[rule_atoms[m_n + i]]
        lo2, up2 = mu[rule_atoms[2 * m_n + i]], mu[rule_atoms[3 * m_n + i]]
        f_lower[i] = min(lo, lo2) if minimum else lo * lo2
        f_upper[i] = min(up, up2) if minimum else up * up2
        values[layout[F_LOWER] + own * m_n + i], values[layout[F_UPPER] + own * m_n + i] = f_lower[i], f_upper[i]
    return fk.covered(f_lower)


@_jit
def _finish(b: int, g: int, tracking, tracking_layout, values, layout, c_work) -> None:
    """Row b's τ = u_PD + u_fuzzy, plus u_e after its step where the law has the compensator."""
    j_n, tau_at = layout[N_JOINTS], tracking_layout[TAU]
    for j in range(j_n):
        tracking[tau_at + g * j_n + j] = values[layout[U_PD] + b * j_n + j] + values[layout[U_FUZZY] + b * j_n + j]
    if layout[COMPENSATED] != 0:
        _compensate(b, g, j_n, tracking[PERIOD], tracking, tracking_layout, values, layout, c_work)
        for j in range(j_n):
            tracking[tau_at + g * j_n + j] += values[layout[U_E] + b * j_n + j]


@_jit
def fuzzy_linear_tick(t: float, q, mode: int, tracking, tracking_layout, values, layout) -> int:
    """τ = u_PD + K_u·XΘ (+ u_e) for an engine linear in the rule outputs, with each row's
    adaptation of Θ (fuzzy_pd.FuzzyPD)."""
    nb, j_n, m_n = layout[N_ROWS], layout[N_JOINTS], layout[N_RULES]
    atom_input, rule_atoms, rows, scratch = _begin(t, q, mode, tracking, tracking_layout, values, layout)
    two_m = 2 * m_n
    mu, f_lower, f_upper, phi, _, _, x_big, step, r_row, seen, work, c_work = scratch
    law, firing = Law(tracking, tracking_layout, values, layout), Firing(atom_input, rule_atoms, mu, f_lower, f_upper)
    adaptation = Adaptation(x_big, r_row, seen, step, work)
    for b in range(nb):
        g = rows[b]
        for j in range(j_n):
            if not _fire(b, g, j, law, firing):
                return 1 + g * j_n + j
            fk.weights(
                layout[ENGINE], f_lower, f_upper, values[layout[ENGINE_P] + b], values[layout[ENGINE_P_PRIME] + b], phi
            )
            x0, x1 = values[layout[E_N] + b * j_n + j], values[layout[E_DOT_N] + b * j_n + j]
            for i in range(m_n):
                x_big[j, i] = x0 * phi[i]
                x_big[j, m_n + i] = x1 * phi[i]
            r_row[j] = x1 + values[layout[LAMBDA] + b * j_n + j] * x0
        if layout[ADAPTS] != 0:
            for j in range(j_n):
                values[layout[R] + b * j_n + j] = r_row[j]
            _adapt(b, law, adaptation)
        theta = layout[THETA] + b * j_n * two_m
        for j in range(j_n):
            y = 0.0
            for k in range(two_m):
                y += x_big[j, k] * values[theta + j * two_m + k]
            values[layout[U_FUZZY] + b * j_n + j] = values[layout[GAIN] + b * j_n + j] * y
        _finish(b, g, tracking, tracking_layout, values, layout, c_work)
    return 0


@_jit
def fuzzy_reduced_tick(t: float, q, mode: int, tracking, tracking_layout, values, layout) -> int:
    """τ = u_PD + K_u·y (+ u_e) for a type-reducing engine (KM, EKM, EIASC, Wu–Mendel) of the rule
    outputs uⁱ = aⁱ₁e_n + aⁱ₂ė_n (fuzzy_pd.FuzzyPD, fixed consequents)."""
    nb, j_n, m_n = layout[N_ROWS], layout[N_JOINTS], layout[N_RULES]
    atom_input, rule_atoms, rows, scratch = _begin(t, q, mode, tracking, tracking_layout, values, layout)
    mu, f_lower, f_upper, _, y_left, four, _, _, _, _, _, c_work = scratch
    law, firing = Law(tracking, tracking_layout, values, layout), Firing(atom_input, rule_atoms, mu, f_lower, f_upper)
    for b in range(nb):
        g = rows[b]
        for j in range(j_n):
            if not _fire(b, g, j, law, firing):
                return 1 + g * j_n + j
            x0, x1 = values[layout[E_N] + b * j_n + j], values[layout[E_DOT_N] + b * j_n + j]
            for i in range(m_n):
                y_left[i] = x0 * values[layout[A1] + b * m_n + i] + x1 * values[layout[A2] + b * m_n + i]
            y = fk.reduced(layout[ENGINE], f_lower, f_upper, y_left, y_left, four)
            values[layout[U_FUZZY] + b * j_n + j] = values[layout[GAIN] + b * j_n + j] * y
        _finish(b, g, tracking, tracking_layout, values, layout, c_work)
    return 0


@_jit
def _adapt(b: int, law: Law, adaptation: Adaptation) -> None:
    """Row b's Θ from its X (J, 2M) and r (J) by its law and robust modifications (fuzzy_pd, robust),
    over one control period; ``adaptation``'s ``seen``, ``xtr`` and ``work`` are scratch."""
    tracking, values, layout = law.tracking, law.values, law.layout
    x_big, r, seen, xtr, work = adaptation
    j_n, two_m, dt = layout[N_JOINTS], 2 * layout[N_RULES], tracking[PERIOD]
    robust, folded = layout[ROBUST] != 0, layout[FOLDED] != 0
    for j in range(j_n):
        seen[j] = _dead_zoned(r[j], values[layout[DEAD_ZONE] + b * j_n + j]) if robust else r[j]
        for k in range(two_m):
            xtr[j, k] = x_big[j, k] * seen[j]
    shared = layout[ANY_SHARED] != 0 and values[layout[SHARED] + b] != 0.0
    if shared:
        for k in range(two_m):
            total = 0.0
            for j in range(j_n):
                total += xtr[j, k]
            for j in range(j_n):
                xtr[j, k] = total
    theta, theta0, f_inv = layout[THETA] + b * j_n * two_m, layout[THETA0] + b * two_m, layout[F_INV]
    gradient = values[layout[GRADIENT] + b]
    diagonal = layout[DIAGONAL_F] != 0
    if folded:  # diagonal F, no robust or algebraic row: Θ += Xᵀr·(dt·F⁻¹)
        for j in range(j_n):
            for k in range(two_m):
                at = theta + j * two_m + k
                values[at] = values[at] + xtr[j, k] * (gradient * (dt * values[f_inv + b * two_m + k]))
        return
    leak = values[layout[SIGMA] + b]
    nu = values[layout[NU] + b]
    size_total = 0.0
    for j in range(j_n):
        size_total += abs(r[j])
    algebraic = layout[ANY_ALGEBRAIC] != 0 and values[layout[ALGEBRAIC] + b] != 0.0
    radius = values[layout[RADIUS] + b]
    drift, out, leaked = work[0], work[1], work[2]
    for j in range(j_n):
        _times_f_inv(xtr[j], f_inv, b, two_m, diagonal, values, out)
        if layout[LEAKS] != 0:
            size = size_total if shared else abs(r[j])
            for k in range(two_m):
                drift[k] = (leak + nu * size) * (values[theta + j * two_m + k] - values[theta0 + k])
            _times_f_inv(drift, f_inv, b, two_m, diagonal, values, leaked)
            for k in range(two_m):
                out[k] = out[k] - leaked[k]
        if algebraic:
            for k in range(two_m):
                values[theta + j * two_m + k] = out[k]
            continue
        norm = 0.0
        for k in range(two_m):
            moved = values[theta + j * two_m + k] + gradient * (dt * out[k])
            drift[k] = moved - values[theta0 + k]
            out[k] = moved
            norm += drift[k] * drift[k]
        norm = math.sqrt(norm)
        outside = layout[PROJECTS] != 0 and norm > radius
        for k in range(two_m):
            values[theta + j * two_m + k] = values[theta0 + k] + drift[k] * (radius / norm) if outside else out[k]


@_jit
def _times_f_inv(v, f_inv: int, b: int, two_m: int, diagonal: bool, values, out) -> None:
    """F⁻¹v for row b's F: diagonal (rows, 2M), or the transposed inverse (rows, 2M, 2M)."""
    if diagonal:
        for k in range(two_m):
            out[k] = v[k] * values[f_inv + b * two_m + k]
        return
    base = f_inv + b * two_m * two_m
    for k in range(two_m):
        total = 0.0
        for i in range(two_m):
            total += v[i] * values[base + i * two_m + k]
        out[k] = total


@_jit
def _compensate(b: int, g: int, j_n: int, dt: float, tracking, tracking_layout, values, layout, work) -> None:
    """Row b's u_e = Ŵᵀψ after one Euler step of Ŵ (compensator.RBFCompensator); ``work`` is scratch
    (4J + pairs + features)."""
    p_n, c_n, pairs = layout[N_FEATURES], layout[N_CENTRES], layout[N_PAIRS]
    e_at, ed_at, q_at, qd_at, qdd_at = (
        tracking_layout[E],
        tracking_layout[E_DOT],
        tracking_layout[Q],
        tracking_layout[QD_EST],
        tracking_layout[QD_D_ROWS],
    )
    w, r, seen = work[:j_n], work[j_n : 2 * j_n], work[2 * j_n : 3 * j_n]
    s, psi = work[4 * j_n : 4 * j_n + pairs], work[4 * j_n + pairs : 4 * j_n + pairs + p_n]
    norm_r = 0.0
    for j in range(j_n):
        at, own = g * j_n + j, b * j_n + j
        lam = values[layout[C_LAMBDA] + own]
        w[j] = tracking[qdd_at + at] + lam * tracking[e_at + at]
        r[j] = tracking[ed_at + at] + lam * tracking[e_at + at]
        seen[j] = _dead_zoned(r[j], values[layout[C_DEAD_ZONE_WIDTH] + own]) if layout[C_DEAD_ZONE] != 0 else r[j]
        norm_r += r[j] * r[j]
    norm_r = math.sqrt(norm_r)
    p = 0
    for i in range(j_n):  # the upper triangle, row-major: q̇ᵢwⱼ + q̇ⱼwᵢ (i < j), q̇ᵢwᵢ
        for j in range(i, j_n):
            qd_i, qd_j = tracking[qd_at + g * j_n + i], tracking[qd_at + g * j_n + j]
            s[p] = qd_i * w[j] + (qd_j * w[i] if i != j else 0.0)
            p += 1
    width = values[layout[C_WIDTH] + b]
    gain_dt = dt * values[layout[C_GAIN] + b]
    leak = values[layout[C_SIGMA] + b] + values[layout[C_NU] + b] * norm_r
    weights = layout[WEIGHTS] + b * p_n * j_n
    frobenius = 0.0
    for c in range(c_n):
        distance = 0.0
        for k in range(1, j_n):
            distance += 1.0 - math.cos(tracking[q_at + g * j_n + k] - values[layout[CENTRES] + c * (j_n - 1) + k - 1])
        phi = math.exp(-distance / (width * width))
        for k in range(pairs):
            psi[c * pairs + k] = phi * s[k]
    for k in range(p_n):
        for j in range(j_n):
            at = weights + k * j_n + j
            step = psi[k] * seen[j]
            if layout[C_LEAKS] != 0:
                step -= leak * values[at]
            values[at] = values[at] + gain_dt * step
            frobenius += values[at] * values[at]
    frobenius = math.sqrt(frobenius)
    radius = values[layout[C_RADIUS] + b]
    scale = radius / frobenius if layout[C_PROJECTS] != 0 and frobenius > radius else 1.0
    for j in range(j_n):
        u = 0.0
        for k in range(p_n):
            at = weights + k * j_n + j
            if scale != 1.0:
                values[at] = values[at] * scale
            u += psi[k] * values[at]
        values[layout[U_E] + b * j_n + j] = u

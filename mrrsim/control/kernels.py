"""Compiled (numba) ticks of a tracking controller: reference, rate estimate, errors and a law's
rows, fused into one call per law (:mod:`mrrsim.control.compiled` packs them).

Each law kernel is called ``kernel(t, q, mode, tf, ti, ws, wi)``:

- ``tf``/``ti``: the controller's float and int workspaces (:data:`TRACK`): the reference's
  components, the rate estimator's state, and per batch row the series the controller reports
  (q_d, q̇_d, e, ė, q̇_est, τ, and the q and q̇_d a state-reading law sees);
- ``ws``/``wi``: the law's (:data:`PD` or :data:`FUZZY`): its parameters per row, its state
  (Θ, Ŵ) and its parts, one flat float64 array with the offsets of its segments in ``wi``,
  behind a header of sizes and flags, then the batch rows the law computes;
- ``mode`` :data:`TRACKED`: q is the measured angles (B, J) at time t, and the kernel first does
  :class:`~mrrsim.control.tracking.TrackingController`'s own work for its rows (q_d(t), q̇_d(t) of
  a :class:`~mrrsim.control.reference.MultiSine` or as given in ``tf``, the rate estimate of
  :class:`~mrrsim.control.rate.RateEstimator`, e and ė (4.9)); :data:`GIVEN`: e, ė and the state
  are already in ``tf`` (a law called on its own).

Every operation follows the NumPy law it mirrors (:mod:`~mrrsim.control.pd`,
:mod:`~mrrsim.control.fuzzy_pd`, :mod:`~mrrsim.control.compensator`,
:mod:`~mrrsim.control.robust`), in the same order, so that the two paths agree to rounding; the
equations are cited there. A kernel returns 0, or 1 + the flat (row, joint) index where the lower
firing strengths all vanish (a :class:`~mrrsim.fuzzy.CoverageError` on the NumPy path).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from mrrsim.fuzzy import kernels as fk

TRACKED, GIVEN = 0, 1

TRACK = ("ref", "prev", "rate", "q_d", "qd_d", "e", "e_dot", "qd_est", "tau", "q", "qd_d_rows")
"""The controller's float segments; ``ti`` holds B, J, K (reference components; 0: given), fresh,
α, then the offsets. ``ref`` is the MultiSine's A, ω, φ, A·ω (each (K, J)) and offset (J)."""
T_B, T_J, T_K, T_FRESH, T_HEAD = 0, 1, 2, 3, 4
(T_REF, T_PREV, T_RATE, T_QD, T_QDD, T_E, T_ED, T_QDEST, T_TAU, T_Q, T_QDDR) = range(T_HEAD, T_HEAD + len(TRACK))
F_ALPHA, F_PERIOD = 0, 1  # tf's first two floats, before the segments

PD = ("kp", "kd", "u_pd")
"""The PD law's float segments, each (rows, J)."""
P_NB, P_J, P_HEAD = 0, 1, 2
P_KP, P_KD, P_UPD = range(P_HEAD, P_HEAD + len(PD))

FUZZY = (
    "kp", "kd", "gain", "e_scale", "e_dot_scale", "lam", "p", "p_prime", "atoms", "a1", "a2", "theta0", "f_inv",
    "gradient", "algebraic", "shared", "sigma", "nu", "radius", "dead_zone", "theta",
    "u_pd", "e_n", "e_dot_n", "f_lower", "f_upper", "r", "u_fuzzy", "u_e",
    "centres", "c_gain", "c_width", "c_sigma", "c_nu", "c_radius", "c_lam", "c_dead_zone", "weights", "scratch",
)  # fmt: skip
"""The fuzzy-PD law's float segments: parameters per row (rows, J) or (rows,), the atoms' trapezoid
edges (rows, atoms, 5), Θ (rows, J, 2M), its parts, then the compensator's (Ŵ (rows, P, J)), and
scratch for one tick (:func:`scratch_sizes`), so that a tick allocates nothing."""
FUZZY_FLAGS = (
    "rows", "joints", "rules", "engine", "minimum", "atoms", "adapts", "folded", "leaks", "projects",
    "diagonal", "robust", "algebraic", "shared", "compensated", "features", "centres", "pairs", "c_leaks",
    "c_projects", "c_dead",
)  # fmt: skip
"""The fuzzy law's header in ``wi``, then the offsets of :data:`FUZZY`, then the atoms' inputs
(atoms), the rules' atoms (inputs × 2 × M: lower, upper) and the batch rows."""
(
    Z_NB, Z_J, Z_M, Z_ENGINE, Z_MIN, Z_ATOMS, Z_ADAPTS, Z_FOLDED, Z_LEAKS, Z_PROJECTS, Z_DIAG, Z_ROBUST,
    Z_ALG, Z_SHARED, Z_COMP, Z_P, Z_C, Z_PAIRS, Z_CLEAKS, Z_CPROJECTS, Z_CDEAD,
) = range(len(FUZZY_FLAGS))  # fmt: skip
Z_HEAD = len(FUZZY_FLAGS)
(
    O_KP, O_KD, O_GAIN, O_ESC, O_EDSC, O_LAM, O_P, O_PP, O_ATOMS, O_A1, O_A2, O_THETA0, O_FINV, O_GRAD, O_ALG,
    O_SHARED, O_SIGMA, O_NU, O_RADIUS, O_DZ, O_THETA, O_UPD, O_EN, O_EDN, O_FL, O_FU, O_R, O_UFZ, O_UE, O_CENTRES,
    O_CGAIN, O_CWIDTH, O_CSIGMA, O_CNU, O_CRADIUS, O_CLAM, O_CDZ, O_W, O_SCRATCH,
) = range(Z_HEAD, Z_HEAD + len(FUZZY))  # fmt: skip
Z_TABLES = Z_HEAD + len(FUZZY)

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def scratch_sizes(atoms: int, rules: int, joints: int, pairs: int, features: int):
    """The sizes of the tick's scratch, in the order :func:`_scratch` carves them: μ (atoms), f̲, f̄,
    φ, y (M each), 4 floats, X and a step (J, 2M each), r and the r seen (J each), 3 × 2M for the
    adaptation, then the compensator's (4J + pairs + features). The compiler allocates their sum."""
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
def _part(ws, base: int, sizes, i: int):
    """Scratch part i: ``sizes[i]`` floats after the parts before it, from ws[base]."""
    at = base
    for k in range(i):
        at += sizes[k]
    return ws[at : at + sizes[i]]


@_jit
def _scratch(ws, wi):
    """The tick's scratch (:func:`scratch_sizes`), carved from the workspace, X, the step and the
    adaptation's work shaped (J, 2M), (J, 2M) and (3, 2M)."""
    m_n, j_n = wi[Z_M], wi[Z_J]
    sizes = scratch_sizes(wi[Z_ATOMS], m_n, j_n, wi[Z_PAIRS], wi[Z_P])
    base, shape = wi[O_SCRATCH], (j_n, 2 * m_n)
    mu, f_lower, f_upper = _part(ws, base, sizes, 0), _part(ws, base, sizes, 1), _part(ws, base, sizes, 2)
    phi, y, four = _part(ws, base, sizes, 3), _part(ws, base, sizes, 4), _part(ws, base, sizes, 5)
    x_big, step = _part(ws, base, sizes, 6).reshape(shape), _part(ws, base, sizes, 7).reshape(shape)
    r, seen, work = (
        _part(ws, base, sizes, 8),
        _part(ws, base, sizes, 9),
        _part(ws, base, sizes, 10).reshape((3, 2 * m_n)),
    )
    return mu, f_lower, f_upper, phi, y, four, x_big, step, r, seen, work, _part(ws, base, sizes, 11)


@_jit
def track(t: float, q, mode: int, tf, ti, rows) -> None:
    """The controller's own work for batch rows ``rows``: q_d, q̇_d, q̇_est, e, ė (or nothing in GIVEN mode)."""
    if mode == GIVEN:
        return
    j_n, k_n = ti[T_J], ti[T_K]
    o_ref, o_qd, o_qdd = ti[T_REF], ti[T_QD], ti[T_QDD]
    if k_n > 0:  # a MultiSine: offset + Σ A sin(ωt + φ), Σ Aω cos(ωt + φ)
        size = k_n * j_n
        for j in range(j_n):
            s = c = 0.0
            for k in range(k_n):
                at = k * j_n + j
                arg = tf[o_ref + size + at] * t + tf[o_ref + 2 * size + at]
                if k == 0:
                    s, c = tf[o_ref + at] * math.sin(arg), tf[o_ref + 3 * size + at] * math.cos(arg)
                else:
                    s += tf[o_ref + at] * math.sin(arg)
                    c += tf[o_ref + 3 * size + at] * math.cos(arg)
            tf[o_qd + j] = tf[o_ref + 4 * size + j] + s
            tf[o_qdd + j] = c
    fresh = ti[T_FRESH] != 0
    alpha, period = tf[F_ALPHA], tf[F_PERIOD]
    o_prev, o_rate, o_e, o_ed, o_est = ti[T_PREV], ti[T_RATE], ti[T_E], ti[T_ED], ti[T_QDEST]
    o_q, o_qddr = ti[T_Q], ti[T_QDDR]
    for g in rows:
        for j in range(j_n):
            at = g * j_n + j
            qm = q[g, j]
            if not fresh:
                difference = (qm - tf[o_prev + at]) / period
                tf[o_rate + at] = tf[o_rate + at] + alpha * (difference - tf[o_rate + at])
            tf[o_prev + at] = qm
            tf[o_est + at] = tf[o_rate + at]
            tf[o_e + at] = tf[o_qd + j] - qm
            tf[o_ed + at] = tf[o_qdd + j] - tf[o_rate + at]
            tf[o_q + at] = qm
            tf[o_qddr + at] = tf[o_qdd + j]


@_jit
def pd_tick(t: float, q, mode: int, tf, ti, ws, wi) -> int:
    """u_PD = Kp·e + Kd·ė (4.23) for the law's rows; τ = u_PD."""
    nb, j_n = wi[P_NB], wi[P_J]
    rows = wi[P_HEAD + len(PD) : P_HEAD + len(PD) + nb]
    track(t, q, mode, tf, ti, rows)
    o_e, o_ed, o_tau = ti[T_E], ti[T_ED], ti[T_TAU]
    for r in range(nb):
        g = rows[r]
        for j in range(j_n):
            at, own = g * j_n + j, r * j_n + j
            u = ws[wi[P_KP] + own] * tf[o_e + at] + ws[wi[P_KD] + own] * tf[o_ed + at]
            ws[wi[P_UPD] + own] = u
            tf[o_tau + at] = u
    return 0


@_jit
def _dead_zoned(r: float, width: float) -> float:
    """sign(r)·max(|r| − δ, 0), robust.dead_zoned."""
    return np.sign(r) * max(abs(r) - width, 0.0)


@_jit
def _tables(wi):
    """The law's atoms' inputs, its rules' atoms (input, bound, rule) and its batch rows, from ``wi``."""
    n_atoms, m_n, nb = wi[Z_ATOMS], wi[Z_M], wi[Z_NB]
    start = Z_TABLES + n_atoms + 4 * m_n
    return wi[Z_TABLES : Z_TABLES + n_atoms], wi[Z_TABLES + n_atoms : start], wi[start : start + nb]


@_jit
def _begin(t: float, q, mode: int, tf, ti, ws, wi):
    """What both fuzzy ticks start with: the tables, the controller's own work for the law's rows
    (:func:`track`) and the tick's scratch."""
    atom_input, rule_atoms, rows = _tables(wi)
    track(t, q, mode, tf, ti, rows)
    return atom_input, rule_atoms, rows, _scratch(ws, wi)


@_jit
def _fire(b: int, g: int, j: int, tf, ti, ws, wi, atom_input, rule_atoms, mu, f_lower, f_upper) -> bool:
    """Row b's joint j (batch row g): u_PD (4.23), e_n and ė_n clipped to [-1, 1], the rules' firing
    (f̲, f̄) into ``f_lower``/``f_upper``, all recorded as parts; whether Σf̲ covers the input."""
    j_n, m_n, n_atoms = wi[Z_J], wi[Z_M], wi[Z_ATOMS]
    at, own = g * j_n + j, b * j_n + j
    e, e_dot = tf[ti[T_E] + at], tf[ti[T_ED] + at]
    ws[wi[O_UPD] + own] = ws[wi[O_KP] + own] * e + ws[wi[O_KD] + own] * e_dot
    x0 = max(min(e / ws[wi[O_ESC] + own], 1.0), -1.0)
    x1 = max(min(e_dot / ws[wi[O_EDSC] + own], 1.0), -1.0)
    ws[wi[O_EN] + own], ws[wi[O_EDN] + own] = x0, x1
    for a in range(n_atoms):
        p = wi[O_ATOMS] + (b * n_atoms + a) * 5
        mu[a] = fk.trapezoid(x0 if atom_input[a] == 0 else x1, ws[p], ws[p + 1], ws[p + 2], ws[p + 3], ws[p + 4])
    minimum = wi[Z_MIN] != 0
    for i in range(m_n):
        lo, up = mu[rule_atoms[i]], mu[rule_atoms[m_n + i]]
        lo2, up2 = mu[rule_atoms[2 * m_n + i]], mu[rule_atoms[3 * m_n + i]]
        f_lower[i] = min(lo, lo2) if minimum else lo * lo2
        f_upper[i] = min(up, up2) if minimum else up * up2
        ws[wi[O_FL] + own * m_n + i], ws[wi[O_FU] + own * m_n + i] = f_lower[i], f_upper[i]
    return fk.covered(f_lower)


@_jit
def _finish(b: int, g: int, tf, ti, ws, wi, c_work) -> None:
    """Row b's τ = u_PD + u_fuzzy, plus u_e after its step where the law has the compensator."""
    j_n, o_tau = wi[Z_J], ti[T_TAU]
    for j in range(j_n):
        tf[o_tau + g * j_n + j] = ws[wi[O_UPD] + b * j_n + j] + ws[wi[O_UFZ] + b * j_n + j]
    if wi[Z_COMP] != 0:
        _compensate(b, g, j_n, tf[F_PERIOD], tf, ti, ws, wi, c_work)
        for j in range(j_n):
            tf[o_tau + g * j_n + j] += ws[wi[O_UE] + b * j_n + j]


@_jit
def fuzzy_linear_tick(t: float, q, mode: int, tf, ti, ws, wi) -> int:
    """τ = u_PD + K_u·XΘ (+ u_e) for an engine linear in the rule outputs, with each row's
    adaptation of Θ (fuzzy_pd.FuzzyPD)."""
    nb, j_n, m_n = wi[Z_NB], wi[Z_J], wi[Z_M]
    atom_input, rule_atoms, rows, scratch = _begin(t, q, mode, tf, ti, ws, wi)
    two_m = 2 * m_n
    mu, f_lower, f_upper, phi, _, _, x_big, step, r_row, seen, work, c_work = scratch
    for b in range(nb):
        g = rows[b]
        for j in range(j_n):
            if not _fire(b, g, j, tf, ti, ws, wi, atom_input, rule_atoms, mu, f_lower, f_upper):
                return 1 + g * j_n + j
            fk.weights(wi[Z_ENGINE], f_lower, f_upper, ws[wi[O_P] + b], ws[wi[O_PP] + b], phi)
            x0, x1 = ws[wi[O_EN] + b * j_n + j], ws[wi[O_EDN] + b * j_n + j]
            for i in range(m_n):
                x_big[j, i] = x0 * phi[i]
                x_big[j, m_n + i] = x1 * phi[i]
            r_row[j] = x1 + ws[wi[O_LAM] + b * j_n + j] * x0
        if wi[Z_ADAPTS] != 0:
            for j in range(j_n):
                ws[wi[O_R] + b * j_n + j] = r_row[j]
            _adapt(b, j_n, two_m, x_big, r_row, seen, step, work, tf[F_PERIOD], ws, wi)
        theta = wi[O_THETA] + b * j_n * two_m
        for j in range(j_n):
            y = 0.0
            for k in range(two_m):
                y += x_big[j, k] * ws[theta + j * two_m + k]
            ws[wi[O_UFZ] + b * j_n + j] = ws[wi[O_GAIN] + b * j_n + j] * y
        _finish(b, g, tf, ti, ws, wi, c_work)
    return 0


@_jit
def fuzzy_reduced_tick(t: float, q, mode: int, tf, ti, ws, wi) -> int:
    """τ = u_PD + K_u·y (+ u_e) for a type-reducing engine (KM, EKM, EIASC, Wu–Mendel) of the rule
    outputs uⁱ = aⁱ₁e_n + aⁱ₂ė_n (fuzzy_pd.FuzzyPD, fixed consequents)."""
    nb, j_n, m_n = wi[Z_NB], wi[Z_J], wi[Z_M]
    atom_input, rule_atoms, rows, scratch = _begin(t, q, mode, tf, ti, ws, wi)
    mu, f_lower, f_upper, _, y_left, four, _, _, _, _, _, c_work = scratch
    for b in range(nb):
        g = rows[b]
        for j in range(j_n):
            if not _fire(b, g, j, tf, ti, ws, wi, atom_input, rule_atoms, mu, f_lower, f_upper):
                return 1 + g * j_n + j
            x0, x1 = ws[wi[O_EN] + b * j_n + j], ws[wi[O_EDN] + b * j_n + j]
            for i in range(m_n):
                y_left[i] = x0 * ws[wi[O_A1] + b * m_n + i] + x1 * ws[wi[O_A2] + b * m_n + i]
            y = fk.reduced(wi[Z_ENGINE], f_lower, f_upper, y_left, y_left, four)
            ws[wi[O_UFZ] + b * j_n + j] = ws[wi[O_GAIN] + b * j_n + j] * y
        _finish(b, g, tf, ti, ws, wi, c_work)
    return 0


@_jit
def _adapt(b: int, j_n: int, two_m: int, x_big, r, seen, xtr, work, dt: float, ws, wi) -> None:
    """Row b's Θ from its X (J, 2M) and r (J) by its law and robust modifications (FuzzyPD._adapt);
    ``seen``, ``xtr`` and ``work`` (3, 2M) are scratch."""
    robust, folded = wi[Z_ROBUST] != 0, wi[Z_FOLDED] != 0
    for j in range(j_n):
        seen[j] = _dead_zoned(r[j], ws[wi[O_DZ] + b * j_n + j]) if robust else r[j]
        for k in range(two_m):
            xtr[j, k] = x_big[j, k] * seen[j]
    shared = wi[Z_SHARED] != 0 and ws[wi[O_SHARED] + b] != 0.0
    if shared:
        for k in range(two_m):
            total = 0.0
            for j in range(j_n):
                total += xtr[j, k]
            for j in range(j_n):
                xtr[j, k] = total
    theta, theta0, f_inv = wi[O_THETA] + b * j_n * two_m, wi[O_THETA0] + b * two_m, wi[O_FINV]
    gradient = ws[wi[O_GRAD] + b]
    diagonal = wi[Z_DIAG] != 0
    if folded:  # diagonal F, no robust or algebraic row: Θ += Xᵀr·(dt·F⁻¹)
        for j in range(j_n):
            for k in range(two_m):
                at = theta + j * two_m + k
                ws[at] = ws[at] + xtr[j, k] * (gradient * (dt * ws[f_inv + b * two_m + k]))
        return
    leak = ws[wi[O_SIGMA] + b]
    nu = ws[wi[O_NU] + b]
    size_total = 0.0
    for j in range(j_n):
        size_total += abs(r[j])
    algebraic = wi[Z_ALG] != 0 and ws[wi[O_ALG] + b] != 0.0
    radius = ws[wi[O_RADIUS] + b]
    drift, out, leaked = work[0], work[1], work[2]
    for j in range(j_n):
        _times_f_inv(xtr[j], f_inv, b, two_m, diagonal, ws, out)
        if wi[Z_LEAKS] != 0:
            size = size_total if shared else abs(r[j])
            for k in range(two_m):
                drift[k] = (leak + nu * size) * (ws[theta + j * two_m + k] - ws[theta0 + k])
            _times_f_inv(drift, f_inv, b, two_m, diagonal, ws, leaked)
            for k in range(two_m):
                out[k] = out[k] - leaked[k]
        if algebraic:
            for k in range(two_m):
                ws[theta + j * two_m + k] = out[k]
            continue
        norm = 0.0
        for k in range(two_m):
            moved = ws[theta + j * two_m + k] + gradient * (dt * out[k])
            drift[k] = moved - ws[theta0 + k]
            out[k] = moved
            norm += drift[k] * drift[k]
        norm = math.sqrt(norm)
        outside = wi[Z_PROJECTS] != 0 and norm > radius
        for k in range(two_m):
            ws[theta + j * two_m + k] = ws[theta0 + k] + drift[k] * (radius / norm) if outside else out[k]


@_jit
def _times_f_inv(v, f_inv: int, b: int, two_m: int, diagonal: bool, ws, out) -> None:
    """F⁻¹v for row b's F: diagonal (rows, 2M), or the transposed inverse (rows, 2M, 2M)."""
    if diagonal:
        for k in range(two_m):
            out[k] = v[k] * ws[f_inv + b * two_m + k]
        return
    base = f_inv + b * two_m * two_m
    for k in range(two_m):
        total = 0.0
        for i in range(two_m):
            total += v[i] * ws[base + i * two_m + k]
        out[k] = total


@_jit
def _compensate(b: int, g: int, j_n: int, dt: float, tf, ti, ws, wi, work) -> None:
    """Row b's u_e = Ŵᵀψ after one Euler step of Ŵ (compensator.RBFCompensator); ``work`` is scratch
    (4J + pairs + features)."""
    p_n, c_n, pairs = wi[Z_P], wi[Z_C], wi[Z_PAIRS]
    o_e, o_ed, o_q, o_qd, o_qdd = ti[T_E], ti[T_ED], ti[T_Q], ti[T_QDEST], ti[T_QDDR]
    w, r, seen = work[:j_n], work[j_n : 2 * j_n], work[2 * j_n : 3 * j_n]
    s, psi = work[4 * j_n : 4 * j_n + pairs], work[4 * j_n + pairs : 4 * j_n + pairs + p_n]
    norm_r = 0.0
    for j in range(j_n):
        at, own = g * j_n + j, b * j_n + j
        lam = ws[wi[O_CLAM] + own]
        w[j] = tf[o_qdd + at] + lam * tf[o_e + at]
        r[j] = tf[o_ed + at] + lam * tf[o_e + at]
        seen[j] = _dead_zoned(r[j], ws[wi[O_CDZ] + own]) if wi[Z_CDEAD] != 0 else r[j]
        norm_r += r[j] * r[j]
    norm_r = math.sqrt(norm_r)
    p = 0
    for i in range(j_n):  # the upper triangle, row-major: q̇ᵢwⱼ + q̇ⱼwᵢ (i < j), q̇ᵢwᵢ
        for j in range(i, j_n):
            qd_i, qd_j = tf[o_qd + g * j_n + i], tf[o_qd + g * j_n + j]
            s[p] = qd_i * w[j] + (qd_j * w[i] if i != j else 0.0)
            p += 1
    width = ws[wi[O_CWIDTH] + b]
    gain_dt = dt * ws[wi[O_CGAIN] + b]
    leak = ws[wi[O_CSIGMA] + b] + ws[wi[O_CNU] + b] * norm_r
    weights = wi[O_W] + b * p_n * j_n
    frobenius = 0.0
    for c in range(c_n):
        distance = 0.0
        for k in range(1, j_n):
            distance += 1.0 - math.cos(tf[o_q + g * j_n + k] - ws[wi[O_CENTRES] + c * (j_n - 1) + k - 1])
        phi = math.exp(-distance / (width * width))
        for k in range(pairs):
            psi[c * pairs + k] = phi * s[k]
    for k in range(p_n):
        for j in range(j_n):
            at = weights + k * j_n + j
            step = psi[k] * seen[j]
            if wi[Z_CLEAKS] != 0:
                step -= leak * ws[at]
            ws[at] = ws[at] + gain_dt * step
            frobenius += ws[at] * ws[at]
    frobenius = math.sqrt(frobenius)
    radius = ws[wi[O_CRADIUS] + b]
    scale = radius / frobenius if wi[Z_CPROJECTS] != 0 and frobenius > radius else 1.0
    for j in range(j_n):
        u = 0.0
        for k in range(p_n):
            at = weights + k * j_n + j
            if scale != 1.0:
                ws[at] = ws[at] * scale
            u += psi[k] * ws[at]
        ws[wi[O_UE] + b * j_n + j] = u

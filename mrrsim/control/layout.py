"""The control kernels' workspaces, declared once: every named index of ``tracking`` and of a law's
``values``/``layout`` (:mod:`mrrsim.control.kernels`).

Each group below is a header of named scalars, then named segments whose offsets the workspace
(:class:`~mrrsim.control.workspace.Workspace`) writes after the header, or named float blocks of
given sizes. From these tables come :data:`INDICES`, every index by name: the numba kernels' module
constants (``from mrrsim.control.layout import *``), the C export's ``#define``\\s and its index list
(:mod:`mrrsim.control.export_c`), and the segment names the laws pack (:data:`TRACK`, :data:`PD`,
:data:`JOINT`, :data:`FUZZY`). Nothing is numbered by hand.

numba's cache keys a kernel on its own file: after editing this one, clear the cache
(``find mrrsim -name '*.nbi' -delete``) or touch ``kernels.py``.
"""

from __future__ import annotations

from mrrsim.fuzzy.membership import KERNEL_WIDTH

#: The controller's header in ``tracking_layout``: rows B, joints J, reference components K (0:
#: given), whether the rate estimate is fresh; then the offsets of :data:`TRACK_SEGMENTS`.
TRACK_HEADER = ("TRACK_ROWS", "TRACK_JOINTS", "TRACK_COMPONENTS", "TRACK_FRESH")
#: The controller's float segments, (index, segment): ``ref`` the MultiSine's A, ω, φ, A·ω (each
#: (K, J)) and offset (J); ``state`` the rate filter's (B, J, 3), ``rate`` its estimate (B, J); per
#: batch row q_d, q̇_d, e, ė, q̇_est, τ, and the q and q̇_d a state-reading law sees; the reference's
#: q̈_d (J) and per batch row (B, J); the robot's model terms at the tick's estimate (q, q̇_est) that the loop fills for a law
#: that asks (:mod:`mrrsim.control.model_terms`): g(q̂) and c(q̂, q̂̇) + g(q̂) (B, J), M(q̂) (B, J, J),
#: and the friction model's Coulomb and viscous coefficients (B, J, 2).
TRACK_SEGMENTS = (
    ("REF", "ref"), ("RATE_STATE", "state"), ("RATE", "rate"), ("Q_D", "q_d"), ("QD_D", "qd_d"), ("E", "e"),
    ("E_DOT", "e_dot"), ("QD_EST", "qd_est"), ("TAU", "tau"), ("Q", "q"), ("QD_D_ROWS", "qd_d_rows"),
    ("QDD_D", "qdd_d"), ("QDD_D_ROWS", "qdd_d_rows"), ("GRAVITY", "gravity"), ("BIAS", "bias"), ("MASS", "mass"),
    ("FRICTION", "friction"),
)  # fmt: skip
#: ``tracking``'s first floats, before the segments, (index, floats): the control period T, then the
#: rate filter's A (3 × 3), B, C, D, s_q, s_v (:meth:`mrrsim.control.rate.RateFilter.coefficients`).
TRACK_LEAD = (("PERIOD", 1), ("RATE_A", 9), ("RATE_B", 3), ("RATE_C", 3), ("RATE_D", 1), ("RATE_SQ", 3), ("RATE_SV", 3))

#: The PD law's header: rows, joints; then its segments, each (rows, J).
PD_HEADER = ("PD_ROWS", "PD_JOINTS")
PD_SEGMENTS = (("PD_KP", "kp"), ("PD_KD", "kd"), ("PD_U", "u_pd"))

#: The joint-space baselines' law (:mod:`mrrsim.control.baseline`): its header, (index, flag): rows,
#: joints, which law (:data:`JOINT_KINDS`), whether g(q̂) and the friction model are added, whether the
#: friction's velocity is the estimate (else the reference's q̇_d), whether a sliding mode acts
#: through M(q̂); then the offsets of :data:`JOINT_SEGMENTS`, then the batch rows.
JOINT_HEADER = (
    ("JL_ROWS", "rows"), ("JL_JOINTS", "joints"), ("JL_KIND", "kind"), ("JL_GRAVITY", "gravity"),
    ("JL_FRICTION", "friction"), ("JL_FRICTION_ESTIMATE", "estimate"), ("JL_INERTIAL", "inertial"),
)  # fmt: skip
#: Its float segments, each (rows, J) but the scratch (2J): gains, the integral's bound and state, the
#: sliding surface's slope, gain and boundary layer, the Coulomb term's smoothing velocity, the parts.
JOINT_SEGMENTS = (
    ("JL_KP", "kp"), ("JL_KD", "kd"), ("JL_KI", "ki"), ("JL_I_LIMIT", "i_limit"), ("JL_INTEGRAL", "integral"),
    ("JL_SLOPE", "slope"), ("JL_SWITCHING", "switching"), ("JL_LAYER", "layer"), ("JL_SMOOTHING", "smoothing"),
    ("JL_U_PD", "u_pd"), ("JL_U_I", "u_i"), ("JL_U_S", "u_s"), ("JL_U_MODEL", "u_model"), ("JL_S", "s"),
    ("JL_SCRATCH", "scratch"),
)  # fmt: skip
#: The joint-space laws, in the order of their codes (``JL_KIND``).
JOINT_KINDS = ("KIND_PID", "KIND_PD_MODEL", "KIND_COMPUTED_TORQUE", "KIND_SLIDING_MODE")

#: The fuzzy law's header in ``layout``, (index, flag) as the law's ``flags`` name them; then the
#: offsets of :data:`FUZZY_SEGMENTS`, then the tables: the atoms' inputs (atoms), the rules' atoms
#: (inputs × 2 × M: lower, upper) and the batch rows.
FUZZY_HEADER = (
    ("N_ROWS", "rows"), ("N_JOINTS", "joints"), ("N_RULES", "rules"), ("ENGINE", "engine"),
    ("MINIMUM_TNORM", "minimum"), ("N_ATOMS", "atoms"), ("ADAPTS", "adapts"), ("FOLDED", "folded"),
    ("LEAKS", "leaks"), ("PROJECTS", "projects"), ("DIAGONAL_F", "diagonal"), ("ROBUST", "robust"),
    ("ANY_ALGEBRAIC", "algebraic"), ("ANY_SHARED", "shared"), ("COMPENSATED", "compensated"),
    ("N_FEATURES", "features"), ("N_CENTRES", "centres"), ("N_PAIRS", "pairs"), ("C_LEAKS", "c_leaks"),
    ("C_PROJECTS", "c_projects"), ("C_DEAD_ZONE", "c_dead"), ("TRAPEZOIDS", "trapezoids"),
)  # fmt: skip
#: The fuzzy-PD law's float segments, (index, segment): parameters per row (rows, J) or (rows,),
#: each atom's membership code and parameters (rows, atoms, :data:`ATOM_WIDTH`), Θ (rows, J, 2M),
#: its parts, then the compensator's (Ŵ (rows, P, J)), and scratch for one tick
#: (:func:`mrrsim.control.kernels.scratch_sizes`), so that a tick allocates nothing.
FUZZY_SEGMENTS = (
    ("KP", "kp"), ("KD", "kd"), ("GAIN", "gain"), ("E_SCALE", "e_scale"), ("E_DOT_SCALE", "e_dot_scale"),
    ("LAMBDA", "lam"), ("ENGINE_P", "p"), ("ENGINE_P_PRIME", "p_prime"), ("ATOMS", "atoms"), ("A1", "a1"),
    ("A2", "a2"), ("THETA0", "theta0"), ("F_INV", "f_inv"), ("GRADIENT", "gradient"), ("ALGEBRAIC", "algebraic"),
    ("SHARED", "shared"), ("SIGMA", "sigma"), ("NU", "nu"), ("RADIUS", "radius"), ("DEAD_ZONE", "dead_zone"),
    ("THETA", "theta"), ("U_PD", "u_pd"), ("E_N", "e_n"), ("E_DOT_N", "e_dot_n"), ("F_LOWER", "f_lower"),
    ("F_UPPER", "f_upper"), ("R", "r"), ("U_FUZZY", "u_fuzzy"), ("U_E", "u_e"), ("CENTRES", "centres"),
    ("C_GAIN", "c_gain"), ("C_WIDTH", "c_width"), ("C_SIGMA", "c_sigma"), ("C_NU", "c_nu"), ("C_RADIUS", "c_radius"),
    ("C_LAMBDA", "c_lam"), ("C_DEAD_ZONE_WIDTH", "c_dead_zone"), ("WEIGHTS", "weights"), ("SCRATCH", "scratch"),
)  # fmt: skip


def _run(names, start: int = 0) -> dict[str, int]:
    """Consecutive indices from ``start``."""
    return {name: start + k for k, name in enumerate(names)}


def _blocks(sizes) -> dict[str, int]:
    """Each block's first index, blocks laid end to end from 0."""
    out, at = {}, 0
    for name, size in sizes:
        out[name], at = at, at + size
    return out


def _once(*groups: dict[str, int]) -> dict[str, int]:
    """The groups merged; a name in two of them is an error."""
    out: dict[str, int] = {}
    for group in groups:
        twice = out.keys() & group.keys()
        if twice:
            raise ValueError(f"the kernels' layout declares {sorted(twice)} twice")
        out.update(group)
    return out


INDICES: dict[str, int] = _once(
    _run(TRACK_HEADER),
    {"TRACK_HEAD": len(TRACK_HEADER)},
    _run([i for i, _ in TRACK_SEGMENTS], len(TRACK_HEADER)),
    _blocks(TRACK_LEAD),
    {"TRACK_FLOATS": sum(size for _, size in TRACK_LEAD)},
    _run(PD_HEADER),
    {"PD_HEAD": len(PD_HEADER), "PD_SEGMENTS": len(PD_SEGMENTS)},
    _run([i for i, _ in PD_SEGMENTS], len(PD_HEADER)),
    _run([i for i, _ in JOINT_HEADER]),
    {"JL_HEAD": len(JOINT_HEADER), "JL_SEGMENTS": len(JOINT_SEGMENTS)},
    _run([i for i, _ in JOINT_SEGMENTS], len(JOINT_HEADER)),
    _run(JOINT_KINDS),
    _run([i for i, _ in FUZZY_HEADER]),
    {"FUZZY_HEAD": len(FUZZY_HEADER), "TABLES": len(FUZZY_HEADER) + len(FUZZY_SEGMENTS)},
    _run([i for i, _ in FUZZY_SEGMENTS], len(FUZZY_HEADER)),
    {"ATOM_WIDTH": 1 + KERNEL_WIDTH},
)
"""Every named index of the kernels' workspaces, by name."""

TRACK = tuple(segment for _, segment in TRACK_SEGMENTS)
"""The controller's float segments, in order, as the runner packs them."""
PD = tuple(segment for _, segment in PD_SEGMENTS)
"""The PD law's float segments, in order."""
JOINT = tuple(segment for _, segment in JOINT_SEGMENTS)
"""The joint-space baselines' float segments, in order."""
JOINT_FLAGS = tuple(flag for _, flag in JOINT_HEADER)
"""The joint-space baselines' header flags, in order."""
FUZZY = tuple(segment for _, segment in FUZZY_SEGMENTS)
"""The fuzzy-PD law's float segments, in order."""
FUZZY_FLAGS = tuple(flag for _, flag in FUZZY_HEADER)
"""The fuzzy law's header flags, in order, as the law packs them."""

globals().update(INDICES)
__all__ = [*INDICES, "TRACK", "PD", "JOINT", "JOINT_FLAGS", "FUZZY", "FUZZY_FLAGS"]

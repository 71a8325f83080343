"""The compilers of mrrsim's laws (:data:`mrrsim.control.compiled.COMPILERS`): PD, the fuzzy-PD
family with its compensator, and stacks of them, each packed into the workspace its kernel in
:mod:`mrrsim.control.kernels` reads."""

from __future__ import annotations

import numpy as np

from mrrsim.control import kernels as ck
from mrrsim.control.compensator import RBFCompensator
from mrrsim.control.compiled import Member, Workspace, members, register_compiler
from mrrsim.control.fuzzy_pd import FuzzyPD
from mrrsim.control.pd import PD
from mrrsim.control.stack import Stack, as_slice
from mrrsim.fuzzy import Trapezoidal
from mrrsim.fuzzy import kernels as fk


def _rows(value, n: int, trailing: tuple[int, ...] = ()) -> np.ndarray:
    """A law parameter broadcast to n rows (a law of one row runs every row with it)."""
    value = np.asarray(value, dtype=float)
    if value.ndim > len(trailing) and value.shape[0] not in (1, n):
        raise ValueError(f"a parameter of {value.shape[0]} rows cannot run {n}")
    return np.broadcast_to(
        value.reshape(value.shape if value.ndim > len(trailing) else (1, *value.shape)), (n, *trailing)
    )


def _pd(law: PD, rows: np.ndarray, n_joints: int):
    nb = rows.size
    values = {
        "kp": _rows(law.kp, nb, (n_joints,)),
        "kd": _rows(law.kd, nb, (n_joints,)),
        "u_pd": np.zeros((nb, n_joints)),
    }
    space = Workspace(ck.PD, values)
    wi = np.array([nb, n_joints, *space.offsets, *rows], dtype=np.int64)
    return [(Member(ck.pd_tick, space.data, wi, {"u_pd": space.view("u_pd")}), as_slice(rows))]


def _atoms(law: FuzzyPD, nb: int) -> tuple[np.ndarray, np.ndarray] | None:
    """Every atom's trapezoid edges (nb, atoms, 5) and input (atoms,), or None for other sets."""
    banks = law.rule_base._banks
    if any(type(bank) is not Trapezoidal for bank, _ in banks):
        return None
    edges = [
        np.stack(
            [
                np.broadcast_to(getattr(b, k), b.a.shape)
                for k in ("_inv_rise", "_rise_offset", "_inv_fall", "_fall_offset", "height")
            ],
            axis=-1,
        )
        for b, _ in banks
    ]
    joined = np.concatenate([e.reshape(e.shape[0], -1, 5) for e in edges], axis=1)
    return _rows(joined, nb, joined.shape[1:]), np.concatenate([inputs for _, inputs in banks])


def _fuzzy_pd(law: FuzzyPD, rows: np.ndarray, n_joints: int):
    kernel = fk.KERNELS.get(law.engine.name)
    atoms = _atoms(law, rows.size)
    if kernel is None or atoms is None or law.rule_base.tnorm not in ("product", "minimum") or law.theta is None:
        return None
    values, flags = _fuzzy_values(law, rows.size, n_joints, kernel, atoms[0])
    flags["atoms"] = atoms[1].size
    comp = law.compensator
    if comp is not None:
        values |= _compensator(comp, rows.size, n_joints)
        basis = comp.basis
        flags |= dict(
            features=basis.size, centres=basis.n_centres, pairs=basis._i.size, c_leaks=comp._leaks,
            c_projects=comp._projects, c_dead=comp._dead,
        )  # fmt: skip
    values["scratch"] = np.zeros(
        sum(ck.scratch_sizes(*(int(flags.get(k, 0)) for k in ("atoms", "rules", "joints", "pairs", "features"))))
    )
    space = Workspace(ck.FUZZY, values)
    header = [int(flags.get(name, 0)) for name in ck.FUZZY_FLAGS]
    rule_atoms = np.stack(law.rule_base._input_atoms).ravel()  # (input, lower/upper, rule)
    wi = np.array([*header, *space.offsets, *atoms[1], *rule_atoms, *rows], dtype=np.int64)
    law.theta = space.view("theta")
    if comp is not None:
        comp.weights = space.view("weights")
    keys = ["u_pd", "e_n", "e_dot_n", "f_lower", "f_upper"]
    keys += ["r", "theta"] if law._any_adapts and law.engine.linear else []
    keys += ["u_fuzzy"] + (["u_e"] if comp is not None else [])
    tick = ck.fuzzy_linear_tick if law.engine.linear else ck.fuzzy_reduced_tick
    return [(Member(tick, space.data, wi, {k: space.view(k) for k in keys}), as_slice(rows))]


def _fuzzy_values(law: FuzzyPD, nb: int, j_n: int, kernel, atoms: np.ndarray) -> tuple[dict, dict]:
    """The fuzzy-PD law's segments for :data:`~mrrsim.control.kernels.FUZZY` (every parameter
    broadcast to nb rows, Θ, zeroed parts) and its flags, without the compensator's."""
    code, engine_params = kernel
    p, p_prime = engine_params(law.params)
    a = law.rule_base.consequents.coefficients  # (rows, M, 3)
    m_n = a.shape[-2]
    per_joint = {k: _rows(v, nb, (j_n,)) for k, v in (
        ("kp", law.pd.kp), ("kd", law.pd.kd), ("gain", law.gain), ("e_scale", law.e_scale),
        ("e_dot_scale", law.e_dot_scale), ("lam", law.lam), ("dead_zone", law._dead_zone),
    )}  # fmt: skip
    per_row = {k: _rows(np.reshape(v, (-1,)), nb, ()) for k, v in (
        ("p", p), ("p_prime", p_prime), ("gradient", law._gradient), ("algebraic", law._algebraic),
        ("shared", law._shared), ("sigma", law._sigma), ("nu", law._nu), ("radius", law._radius),
    )}  # fmt: skip
    diagonal = law._f_inv_diag is not None
    f_inv = law._f_inv_diag[:, 0] if diagonal else law._f_inv_t[:, 0]
    parts = {"u_pd": (j_n,), "e_n": (j_n,), "e_dot_n": (j_n,), "f_lower": (j_n, m_n), "f_upper": (j_n, m_n)}
    parts |= {"r": (j_n,), "u_fuzzy": (j_n,), "u_e": (j_n,)}
    values = {
        **per_joint,
        **per_row,
        "atoms": atoms,
        "a1": _rows(a[..., 1], nb, (m_n,)),
        "a2": _rows(a[..., 2], nb, (m_n,)),
        "theta0": _rows(law.theta0, nb, law.theta0.shape[1:]),
        "f_inv": _rows(f_inv, nb, f_inv.shape[1:]),
        "theta": law.theta,
        **{k: np.zeros((nb, *shape)) for k, shape in parts.items()},
    }
    flags = dict(
        rows=nb, joints=j_n, rules=m_n, engine=code, minimum=law.rule_base.tnorm == "minimum",
        adapts=law._any_adapts, folded=diagonal and not (law._any_algebraic or law._robust), leaks=law._leaks,
        projects=law._projects, diagonal=diagonal, robust=law._robust, algebraic=law._any_algebraic,
        shared=law._any_shared, compensated=law.compensator is not None,
    )  # fmt: skip
    return values, flags


def _compensator(comp: RBFCompensator, nb: int, j_n: int) -> dict[str, np.ndarray]:
    if comp.weights is None:
        raise RuntimeError("reset the compensator before compiling it")
    return {
        "centres": comp.basis.centres,
        **{
            f"c_{k}": _rows(np.reshape(getattr(comp, k), (-1,)), nb, ())
            for k in ("gain", "width", "sigma", "nu", "radius")
        },
        "c_lam": _rows(comp.lam, nb, (j_n,)),
        "c_dead_zone": _rows(comp.dead_zone, nb, (j_n,)),
        "weights": comp.weights,
    }


def _stack(law: Stack, rows: np.ndarray, n_joints: int):
    out = []
    for k, ((member, _), index) in enumerate(zip(law.members, law._index)):
        compiled = members(member, rows[index], n_joints)
        if compiled is None:
            return None
        law.note_parts(k, (key for m, _ in compiled for key in m.parts))
        out += compiled
    return out


register_compiler(PD, _pd)
register_compiler(FuzzyPD, _fuzzy_pd)
register_compiler(Stack, _stack)

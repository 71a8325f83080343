"""A common P ≻ 0 for a set of LMIs: solved with cvxpy, or checked for a given P with numpy.

Every LMI here is homogeneous in P (each is L(P) ≻ 0 with L linear), so P is normalised by
trace(P) = 1 and the solver maximises the smallest eigenvalue t over P and every symmetrised
L(P): the LMIs hold with a common P exactly when t > 0, and t is the margin of the binding one.
An LMI may also take slack matrices S ⪰ 0 (named, shared between LMIs, L linear in P and S
jointly, as the S-procedure's multipliers of :mod:`mrrsim.stability.products` are).
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Sequence

import cvxpy as cp
import numpy as np

Matrix = np.ndarray | cp.Expression


@dataclasses.dataclass(frozen=True)
class Lmi:
    """One condition ``build(P, *S) ≻ 0``; ``build`` is linear in P and in the slack matrices
    named by ``slacks`` (each S ⪰ 0, passed in that order), and works on numpy arrays and on
    cvxpy expressions alike."""

    name: str
    """The condition's name in reports (``G211``)."""
    build: Callable[..., Matrix]
    """``build(P, *S)``, the matrix that must be positive definite."""
    slacks: tuple[str, ...] = ()
    """The slack matrices it takes, by name."""


@dataclasses.dataclass(frozen=True)
class Certificate:
    """The answer for one set of LMIs: a common P (trace 1) and every LMI's margin.

    ``status`` is ``"feasible"``, ``"infeasible"`` (the solver found the best margin ≤ 0: no
    common P exists) or ``"solver failure: …"`` (no answer either way)."""

    status: str
    """``"feasible"``, ``"infeasible"`` (the solver found the best margin ≤ 0: no common P exists) or
    ``"solver failure: …"`` (no answer either way)."""
    P: np.ndarray | None
    """The common P (trace 1), or None."""
    margins: dict[str, float]
    """LMI name -> smallest eigenvalue of its symmetrised matrix at P (and ``"P"`` for P itself)."""
    solver_status: str = ""
    """What the solver said."""
    slacks: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    """Slack name -> its value, made positive semidefinite (negative eigenvalues set to 0)."""

    @property
    def feasible(self) -> bool:
        """Whether every LMI holds at P."""
        return self.status == "feasible"

    @property
    def binding(self) -> str | None:
        """The LMI with the smallest margin."""
        return min(self.margins, key=self.margins.get) if self.margins else None


@dataclasses.dataclass(frozen=True)
class Falsification:
    """Whether V = xᵀPx fell at every step of every simulated trajectory (or, for a continuous
    loop, whether V̇ < 0 at every sampled state: then ``steps`` is 1)."""

    trajectories: int
    steps: int
    violations: int
    worst_ratio: float
    """Discrete: the largest V(x(k+1)) / V(x(k)), below 1 when no step violated. Continuous:
    the largest V̇ / V, below 0 when no sample violated."""

    @property
    def passed(self) -> bool:
        return self.violations == 0


def _symmetric(matrix: Matrix) -> Matrix:
    return (matrix + matrix.T) / 2


def margins(lmis: Sequence[Lmi], P: np.ndarray, slacks: dict[str, np.ndarray] | None = None) -> dict[str, float]:
    """Smallest eigenvalue of P and of each symmetrised ``build(P, *S)``, for a given P (and slacks)."""
    P = np.asarray(P, dtype=float)
    slacks = slacks or {}
    out = {"P": float(np.linalg.eigvalsh(_symmetric(P))[0])}
    for lmi in lmis:
        matrix = lmi.build(P, *(slacks[name] for name in lmi.slacks))
        out[lmi.name] = float(np.linalg.eigvalsh(_symmetric(np.asarray(matrix, dtype=float)))[0])
    return out


def positive_semidefinite(matrix: np.ndarray) -> np.ndarray:
    """The symmetric part of ``matrix`` with its negative eigenvalues set to 0."""
    values, vectors = np.linalg.eigh(_symmetric(np.asarray(matrix, dtype=float)))
    return (vectors * np.maximum(values, 0.0)) @ vectors.T


def check(lmis: Sequence[Lmi], P: np.ndarray, tol: float = 0.0) -> Certificate:
    """Whether a given P (for example the thesis's) satisfies every LMI, without solving.

    Parameters
    ----------
    lmis
        The conditions.
    P
        The matrix to check.
    tol
        The margin each LMI needs, > tol.
    """
    P = np.asarray(P, dtype=float)
    if P.ndim != 2 or P.shape[0] != P.shape[1]:
        raise ValueError(f"P must be a square matrix, got shape {P.shape}")
    found = margins(lmis, P)
    return Certificate("feasible" if min(found.values()) > tol else "infeasible", P, found, "checked")


def _linear_map(lmi: Lmi, variables: list[cp.Variable], stacked: cp.Expression) -> cp.Expression:
    """The symmetrised L(P, S…) as one matrix times ``stacked`` (the vecs of ``variables``: P and
    the LMI's slacks, in order), the matrix read off L at each variable's unit matrices (the others
    0) with numpy: the same constraint in a handful of cvxpy atoms instead of the expression tree
    ``build`` makes, which cvxpy would otherwise canonicalise atom by atom. An LMI whose matrices
    hold cvxpy Parameters (DPP) keeps its expression."""
    zeros = [np.zeros(v.shape) for v in variables]
    columns = []
    for position, variable in enumerate(variables):
        order = variable.shape[0]
        for k in range(order * order):
            unit = np.zeros(order * order)
            unit[k] = 1.0
            arguments = zeros[:position] + [unit.reshape((order, order), order="F")] + zeros[position + 1 :]
            image = lmi.build(*arguments)
            if not isinstance(image, np.ndarray):
                return _symmetric(lmi.build(*variables))
            columns.append(_symmetric(image).ravel(order="F"))
    rows = round(np.sqrt(len(columns[0])))
    return _symmetric(cp.reshape(np.column_stack(columns) @ stacked, (rows, rows), order="F"))


class LmiProblem:
    """The cvxpy problem for a set of LMIs, built once. LMIs whose matrices hold cvxpy
    Parameters (DPP) are re-solved for new parameter values without being rebuilt; ``check``
    gives the same LMIs with plain numbers, against which each answer's margins are computed.

    Parameters
    ----------
    lmis
        The conditions.
    size
        n of the n × n P.
    solver
        cvxpy's solver.
    slacks
        The size of each slack matrix, by name; None: none.
    """

    def __init__(
        self, lmis: Sequence[Lmi], size: int, solver: str = "CLARABEL", slacks: dict[str, int] | None = None
    ) -> None:
        """``slacks``: name -> order of each slack matrix the LMIs take (each constrained ⪰ 0)."""
        if not lmis:
            raise ValueError("no LMIs to solve")
        self.lmis, self.solver = list(lmis), solver
        self.P = cp.Variable((size, size), symmetric=True)
        self.t = cp.Variable()
        self.slacks = {name: cp.Variable((k, k), symmetric=True) for name, k in (slacks or {}).items()}
        missing = {name for lmi in self.lmis for name in lmi.slacks} - set(self.slacks)
        if missing:
            raise ValueError(f"the LMIs take slacks with no declared order: {sorted(missing)}")
        constraints = [cp.trace(self.P) == 1, self.P >> self.t * np.eye(size)]
        constraints += [S >> 0 for S in self.slacks.values()]
        stacks: dict[tuple[str, ...], cp.Expression] = {}  # one vec of P and the slacks per slack tuple
        for lmi in self.lmis:
            variables = [self.P] + [self.slacks[name] for name in lmi.slacks]
            if lmi.slacks not in stacks:
                stacks[lmi.slacks] = cp.hstack([cp.vec(v, order="F") for v in variables])
            matrix = _linear_map(lmi, variables, stacks[lmi.slacks])
            constraints.append(matrix >> self.t * np.eye(matrix.shape[0]))
        self.problem = cp.Problem(cp.Maximize(self.t), constraints)

    def solve(self, check: Sequence[Lmi] | None = None, tol: float = 1e-9) -> Certificate:
        """The common P of largest margin (trace P = 1), or why there is none. The verdict comes
        from the margins recomputed with numpy at the solver's P, so a solver's inaccuracy cannot
        turn an infeasible set into a certificate.

        Parameters
        ----------
        check
            The same LMIs with plain numbers, to recompute the margins at the answer; None: these.
        tol
            The margin a feasible answer needs, > tol.
        """
        try:
            self.problem.solve(solver=self.solver)
        except cp.error.SolverError as err:
            return Certificate(f"solver failure: {err}", None, {}, "error")
        status = self.problem.status
        if status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE, cp.UNBOUNDED, cp.UNBOUNDED_INACCURATE):
            return Certificate(f"solver failure: status {status}", None, {}, str(status))
        if self.P.value is None:
            return Certificate(f"solver failure: status {status}", None, {}, str(status))
        value = _symmetric(self.P.value)
        slacks = {name: positive_semidefinite(S.value) for name, S in self.slacks.items()}
        found = margins(self.lmis if check is None else check, value, slacks)
        verdict = "feasible" if min(found.values()) > tol else "infeasible"
        return Certificate(verdict, value, found, str(status), slacks)


def solve(
    lmis: Sequence[Lmi], size: int, solver: str = "CLARABEL", tol: float = 1e-9, slacks: dict[str, int] | None = None
) -> Certificate:
    """The common P of largest margin (trace P = 1) for LMIs with plain numbers, or why there is none.

    Parameters
    ----------
    lmis
        The conditions.
    size
        n of the n × n P.
    solver
        cvxpy's solver.
    tol
        The margin a feasible answer needs, > tol.
    slacks
        The size of each slack matrix, by name; None: none.
    """
    return LmiProblem(lmis, size, solver, slacks).solve(tol=tol)

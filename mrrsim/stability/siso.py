"""The SISO IT2 TSK A2-C0 loop of Sec. 3.3: plant and controller rules, the closed loop, and
two stability certificates for it.

Plant rule i (3.60): xⁱ(k+1) = Σⱼ aⁱⱼ x(k−j+1) + bⁱ u(k); controller rule l (3.54):
uˡ = Σⱼ cˡⱼ x(k−j+1); u(k) = m′Σv̲ˡuˡ/Σv̲ˡ + n′Σv̄ˡuˡ/Σv̄ˡ (3.55) and x(k+1) = mΣf̲ⁱxⁱ/Σf̲ⁱ +
nΣf̄ⁱxⁱ/Σf̄ⁱ (3.62). The state is the delay line x(k) = [x(k), …, x(k−n+1)].

- :func:`thesis_lmis`: (3.85)–(3.87) with the coefficient sets (3.78), (3.80), (3.82), as the
  thesis states them, from its closed-loop matrix (3.69).
- :func:`vertex_lmis`: the loop itself. Substituting (3.55) into (3.62) gives a first row
  (mΣw̲ⁱaⁱ + nΣw̄ⁱaⁱ) + (mΣw̲ⁱbⁱ + nΣw̄ⁱbⁱ)(m′Σv̲ˡcˡ + n′Σv̄ˡcˡ) (normalised weights) above exact
  shift rows. It is multilinear in the four weight vectors, each on a simplex, so C(x) is a
  convex combination of the M²Q² vertex matrices C_ijlq (first row m aⁱ + n aʲ + (m bⁱ + n bʲ)
  (m′cˡ + n′c^q)), and one P with C_vᵀPC_v − P ≺ 0 at every vertex (posed through the Schur
  complement) makes V = xᵀPx decrease along every trajectory: global asymptotic stability.

(3.69) and the loop agree in the first row but not below it: (3.69) weights each shift row of
(3.66) by m + n + (m + n)(m′ + n′) instead of 1, so its C is the loop's only when that sum is 1
(:func:`thesis_closed_loop` against :func:`closed_loop`).
"""

from __future__ import annotations

import dataclasses
import itertools

import cvxpy as cp
import numpy as np

from mrrsim.fuzzy import normalised_firing
from mrrsim.stability.lmi import Certificate, Lmi, LmiProblem, Matrix
from mrrsim.stability.weights import Weights


def companion(first_row: np.ndarray) -> np.ndarray:
    """The n×n matrix of (3.66): ``first_row`` above a sub-diagonal of ones (the delay line)."""
    row = np.asarray(first_row, dtype=float)
    out = np.zeros((row.size, row.size))
    out[0] = row
    out[1:, :-1] = np.eye(row.size - 1)
    return out


@dataclasses.dataclass(frozen=True)
class SisoLoop:
    """Plant rules (a: (M, n), b: (M,)) and controller rules (c: (Q, n)) of an A2-C0 loop."""

    a: np.ndarray
    """The plant rules' coefficients, (M, n)."""
    b: np.ndarray
    """Their input gains, (M,)."""
    c: np.ndarray
    """The controller rules' gains, (Q, n)."""

    def __post_init__(self) -> None:
        a, b, c = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (self.a, self.b, self.c))
        if a.ndim != 2 or c.ndim != 2:
            raise ValueError(f"a and c must be (rules, order) arrays, got shapes {a.shape} and {c.shape}")
        if b.shape != (a.shape[0],):
            raise ValueError(f"b needs one gain per plant rule: {b.shape} for {a.shape[0]} rules")
        if c.shape[1] != a.shape[1]:
            raise ValueError(f"plant order {a.shape[1]} and controller order {c.shape[1]} differ")
        if a.shape[1] < 1 or not (np.isfinite(a).all() and np.isfinite(b).all() and np.isfinite(c).all()):
            raise ValueError("the rule coefficients must be finite")
        object.__setattr__(self, "a", a)
        object.__setattr__(self, "b", b)
        object.__setattr__(self, "c", c)

    @property
    def order(self) -> int:
        """n, the plant's order."""
        return self.a.shape[1]

    @property
    def A(self) -> np.ndarray:
        """A_i of (3.66), (M, n, n)."""
        return np.stack([companion(row) for row in self.a])

    @property
    def B(self) -> np.ndarray:
        """B_{i,l} of (3.66), (M, Q, n, n): first row bⁱ·cˡ."""
        return np.stack([np.stack([companion(bi * cl) for cl in self.c]) for bi in self.b])


def coefficient_sets(w: Weights) -> tuple[list[float], list[float], list[float]]:
    """a (3.78), b (3.80) and c (3.82), every member (equal values included, so that the lists
    keep their length whatever m, n, m′ and n′ are)."""
    m, n, m_p, n_p = w.m, w.n, w.m_prime, w.n_prime
    a = [m * m, m * n, n * n]
    b = [m * m * m_p, m * n * m_p, m * m * n_p, m * n * n_p, n * n * m_p, n * n * n_p]
    c = [
        m * m * m_p * m_p,
        n * n * n_p * n_p,
        m * m * m_p * n_p,
        m * n * m_p * n_p,
        m * m * n_p * n_p,
        m * n * n_p * n_p,
        m * n * m_p * m_p,
        n * n * m_p * m_p,
        n * n * m_p * n_p,
    ]
    return a, b, c


def thesis_lmis(loop: SisoLoop, w: Weights, coefficients: tuple[list, list, list] | None = None) -> list[Lmi]:
    """(3.85)–(3.87) for all i, j ≤ M and l, q ≤ Q, with (3.87)'s second term as Bⱼ,qᵀPBᵢ,ₗ (the
    symmetric part of (3.81); the thesis prints Bⱼ,ₗᵀPBᵢ,q). ``coefficients`` replaces the sets
    a, b, c (for cvxpy Parameters, see :class:`TuningSearch`).

    Parameters
    ----------
    loop
        The loop's rules.
    w
        The plant's m, n and the controller's m′, n′.
    coefficients
        cvxpy Parameters standing in for the sets a, b, c; None: the loop's numbers.
    """
    A, B = loop.A, loop.B
    a_set, b_set, c_set = coefficient_sets(w) if coefficients is None else coefficients
    M, Q = B.shape[:2]
    out = []
    for i, j in itertools.combinations_with_replacement(range(M), 2):
        for k, a in enumerate(a_set):
            out.append(
                Lmi(
                    f"(3.85) i={i + 1} j={j + 1} a{k + 1}",
                    lambda P, i=i, j=j, a=a: P - 18 * a * (A[j].T @ P @ A[i] + A[i].T @ P @ A[j]),
                )
            )
    for i, j, l in itertools.product(range(M), range(M), range(Q)):
        for k, b in enumerate(b_set):
            out.append(
                Lmi(
                    f"(3.86) i={i + 1} j={j + 1} l={l + 1} b{k + 1}",
                    lambda P, i=i, j=j, l=l, b=b: (
                        P
                        - 9 * b * (B[j, l].T @ P @ A[i] + A[i].T @ P @ B[j, l])
                        - 9 * b * (A[j].T @ P @ B[i, l] + B[i, l].T @ P @ A[j])
                    ),
                )
            )
    pairs = list(itertools.product(range(M), range(Q)))
    for (i, l), (j, q) in itertools.combinations_with_replacement(pairs, 2):
        for k, c in enumerate(c_set):
            out.append(
                Lmi(
                    f"(3.87) i={i + 1} l={l + 1} j={j + 1} q={q + 1} c{k + 1}",
                    lambda P, i=i, l=l, j=j, q=q, c=c: P - 18 * c * (B[i, l].T @ P @ B[j, q] + B[j, q].T @ P @ B[i, l]),
                )
            )
    return out


def vertex_parts(loop: SisoLoop, w: Weights) -> dict[tuple[int, int, int, int], tuple[np.ndarray, ...]]:
    """C_ijlq = C0 + m′·E1 + n′·E2 at each vertex: the loop's closed-loop matrix when the lower
    plant weight sits on rule i, the upper on rule j, the lower controller weight on rule l and
    the upper on rule q. C0 = companion(m aⁱ + n aʲ); E1, E2 hold only the first rows
    (m bⁱ + n bʲ) cˡ and (m bⁱ + n bʲ) c^q."""
    out, m, n = {}, w.m, w.n
    M, Q = len(loop.b), len(loop.c)
    for i, j, l, q in itertools.product(range(M), range(M), range(Q), range(Q)):
        gain = m * loop.b[i] + n * loop.b[j]
        E1, E2 = np.zeros((loop.order,) * 2), np.zeros((loop.order,) * 2)
        E1[0], E2[0] = gain * loop.c[l], gain * loop.c[q]
        out[i, j, l, q] = (companion(m * loop.a[i] + n * loop.a[j]), E1, E2)
    return out


def vertex_matrices(loop: SisoLoop, w: Weights) -> dict[tuple[int, int, int, int], np.ndarray]:
    """The vertex matrices C_ijlq at given (m′, n′)."""
    return {v: C0 + w.m_prime * E1 + w.n_prime * E2 for v, (C0, E1, E2) in vertex_parts(loop, w).items()}


def _schur(P: Matrix, C: Matrix) -> Matrix:
    """[[P, CᵀP], [PC, P]] ≻ 0 ⇔ P ≻ 0 and CᵀPC − P ≺ 0."""
    if isinstance(P, np.ndarray) and isinstance(C, np.ndarray):
        return np.block([[P, C.T @ P], [P @ C, P]])
    return cp.bmat([[P, C.T @ P], [P @ C, P]])


def vertex_lmis(loop: SisoLoop, w: Weights) -> list[Lmi]:
    """The sound certificate: C_vᵀPC_v − P ≺ 0 at all M²Q² vertices (Schur form). ``w.m_prime``
    and ``w.n_prime`` may be cvxpy Parameters: C_v is affine in them, so the LMIs stay DPP.

    Parameters
    ----------
    loop
        The loop's rules.
    w
        The plant's m, n and the controller's m′, n′.
    """
    m_p, n_p = w.m_prime, w.n_prime
    return [
        Lmi(f"vertex i={i + 1} j={j + 1} l={l + 1} q={q + 1}", lambda P, C=C0 + m_p * E1 + n_p * E2: _schur(P, C))
        for (i, j, l, q), (C0, E1, E2) in vertex_parts(loop, w).items()
    ]


class TuningSearch:
    """Feasibility of one certificate over many (m′, n′): the cvxpy problem is built once with
    Parameters (DPP) and re-solved at each point. ``certificate`` is ``"vertex"`` (the loop's,
    sound) or ``"thesis"`` ((3.85)–(3.87)).

    Parameters
    ----------
    loop
        The loop's rules.
    plant
        The plant's m, n (the controller's m′, n′ are searched).
    certificate
        ``"vertex"`` or ``"thesis"``.
    solver
        cvxpy's solver.
    """

    def __init__(self, loop: SisoLoop, plant: Weights, certificate: str = "vertex", solver: str = "CLARABEL") -> None:
        """``plant``: its m and n hold; its m′, n′ are what :meth:`solve` varies."""
        if certificate not in ("vertex", "thesis"):
            raise ValueError(f"certificate must be 'vertex' or 'thesis', got {certificate!r}")
        self.loop, self.plant, self.certificate = loop, plant, certificate
        self.parameters = plant.controller(cp.Parameter(), cp.Parameter())
        if certificate == "vertex":
            lmis = vertex_lmis(loop, self.parameters)
        else:
            sizes = [len(s) for s in coefficient_sets(plant.controller(1.0, 1.0))]
            self.coefficients = tuple([cp.Parameter() for _ in range(k)] for k in sizes)
            lmis = thesis_lmis(loop, plant.controller(1.0, 1.0), self.coefficients)
        self.problem = LmiProblem(lmis, loop.order, solver)

    def lmis(self, m_prime: float, n_prime: float) -> list[Lmi]:
        """The same LMIs with plain numbers at (m′, n′).

        Parameters
        ----------
        m_prime, n_prime
            The controller's m′, n′.
        """
        build = vertex_lmis if self.certificate == "vertex" else thesis_lmis
        return build(self.loop, self.plant.controller(m_prime, n_prime))

    def solve(self, m_prime: float, n_prime: float) -> Certificate:
        """The certificate at (m′, n′), re-solving the built problem.

        Parameters
        ----------
        m_prime, n_prime
            The controller's m′, n′.
        """
        self.parameters.m_prime.value, self.parameters.n_prime.value = m_prime, n_prime
        if self.certificate == "thesis":
            values = coefficient_sets(self.plant.controller(m_prime, n_prime))
            for params, row in zip(self.coefficients, values):
                for param, value in zip(params, row):
                    param.value = value
        return self.problem.solve(check=self.lmis(m_prime, n_prime))


def _normalised(*firing) -> tuple[np.ndarray, ...]:
    """The plant's lower and upper and the controller's lower and upper normalised firing strengths."""
    bounds = ("plant lower", "plant upper", "controller lower", "controller upper")
    return tuple(normalised_firing(f, bound) for f, bound in zip(firing, bounds))


def closed_loop(loop: SisoLoop, w: Weights, f_lower, f_upper, v_lower, v_upper) -> np.ndarray:
    """C(x) of the loop itself at given firing strengths: (3.55) substituted into (3.62).

    Parameters
    ----------
    loop
        The loop's rules.
    w
        The plant's m, n and the controller's m′, n′.
    f_lower, f_upper
        The plant rules' lower and upper firing strengths, (M,).
    v_lower, v_upper
        The controller rules' lower and upper firing strengths, (Q,).
    """
    wl, wu, vl, vu = _normalised(f_lower, f_upper, v_lower, v_upper)
    m, n = w.m, w.n
    gain = m * wl @ loop.b + n * wu @ loop.b
    row = m * wl @ loop.a + n * wu @ loop.a + gain * (w.m_prime * vl @ loop.c + w.n_prime * vu @ loop.c)
    return companion(row)


def thesis_closed_loop(loop: SisoLoop, w: Weights, f_lower, f_upper, v_lower, v_upper) -> np.ndarray:
    """C of (3.69) at given firing strengths: the weighted sum of A_i and B_{i,l} as printed.

    Parameters
    ----------
    loop
        The loop's rules.
    w
        The plant's m, n and the controller's m′, n′.
    f_lower, f_upper
        The plant rules' lower and upper firing strengths, (M,).
    v_lower, v_upper
        The controller rules' lower and upper firing strengths, (Q,).
    """
    wl, wu, vl, vu = _normalised(f_lower, f_upper, v_lower, v_upper)
    A, B = loop.A, loop.B
    m, n, m_p, n_p = w.m, w.n, w.m_prime, w.n_prime
    return (
        m * np.einsum("i,ikj->kj", wl, A)
        + n * np.einsum("i,ikj->kj", wu, A)
        + m * m_p * np.einsum("i,l,ilkj->kj", wl, vl, B)
        + m * n_p * np.einsum("i,l,ilkj->kj", wl, vu, B)
        + n * m_p * np.einsum("i,l,ilkj->kj", wu, vl, B)
        + n * n_p * np.einsum("i,l,ilkj->kj", wu, vu, B)
    )

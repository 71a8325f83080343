"""The certificate families of mrrsim.stability.families: a published two-rule benchmark per
Pólya degree against hand-written LMIs and a brute-force bound, loops that no family may certify,
the sampled check against a perturbed P, and the registry's contract over cases a–d."""

from __future__ import annotations

import math

import cvxpy as cp
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mrrsim.config import read_yaml, validate
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.resources import configs_dir
from mrrsim.stability import siso
from mrrsim.stability.cases import car as car_case
from mrrsim.stability.cases import chua as chua_case
from mrrsim.stability.cases import pendulum as pendulum_case
from mrrsim.stability.benchmarks import gridded_common_P, tanaka_wang
from mrrsim.stability.cells import weight_cells, whole_simplex
from mrrsim.stability.families import CERTIFICATES, certify_loop, run_family
from mrrsim.stability.lmi import margins, solve
from mrrsim.stability.mimo import TsLoop, closed_loop
from mrrsim.stability.pendulum import memberships
from mrrsim.stability.polya import polya_lmis, polya_weights
from mrrsim.stability.polytopic import Factor, PolytopicLoop, combine
from mrrsim.stability.cases.siso import loop_and_sets, siso_loop
from mrrsim.stability.cases.ts import check_box, t1_case
from mrrsim.stability.weights import Weights

# --- the benchmark: Tanaka & Wang's two-rule example (mrrsim.stability.benchmarks) -------------


def _pooled(loop: PolytopicLoop, degree: int) -> bool:
    return solve(polya_lmis(loop, whole_simplex(loop), degree), loop.order).feasible


def _refused(certificate) -> bool:
    """A real infeasibility: the solver solved the margin problem to optimality and its best
    margin is ≤ 0, so no common P exists; a solver failure (no answer either way) is not one."""
    return (
        certificate.status == "infeasible"
        and certificate.solver_status == cp.OPTIMAL
        and min(certificate.margins.values()) <= 1e-9
    )


def _family_refused(result) -> bool:
    """Every level of a family refused by a real infeasibility (see :func:`_refused`)."""
    return all(a.status == "infeasible" and _refused(a.certificate) for a in result.attempts)


def _pooled_refused(loop: PolytopicLoop, degree: int, solver: str = "CLARABEL") -> bool:
    return _refused(solve(polya_lmis(loop, whole_simplex(loop), degree), loop.order, solver=solver))


def _by_hand(loop: PolytopicLoop, sets: list[list[tuple[float, tuple[int, int]]]]) -> bool:
    """−(HᵀP + PH) ≻ 0 written out with cvxpy for H = Σ weight·C_ij of each listed set."""
    P, t = cp.Variable((2, 2), symmetric=True), cp.Variable()
    constraints = [cp.trace(P) == 1, P >> t * np.eye(2)]
    for terms in sets:
        H = sum(w * loop.vertices[v] for w, v in terms)
        constraints.append(-(H.T @ P + P @ H) >> t * np.eye(2))
    cp.Problem(cp.Maximize(t), constraints).solve(solver="CLARABEL")
    return t.value > 1e-9


def _binomial(degree: int) -> list[list[tuple[float, tuple[int, int]]]]:
    """Pólya's coefficients for two rules, from the binomial theorem instead of the library's
    multinomial enumeration: (h₁ + h₂)^d · Σ h_i h_j C_ij has at h₁^a h₂^(d+2−a) the coefficient
    Σ_ij C(d, a − n_ij) C_ij, n_ij the number of rule-1 indices in (i, j); normalised to sum 1."""
    sets = []
    for a in range(degree + 3):
        terms = [
            (math.comb(degree, a - n), v)
            for v, n in (((0, 0), 2), ((0, 1), 1), ((1, 0), 1), ((1, 1), 0))
            if 0 <= a - n <= degree
        ]
        total = sum(w for w, _ in terms)
        sets.append([(w / total, v) for w, v in terms])
    return sets


# Tanaka & Wang's relaxed condition (C_ii, and (C_ij + C_ji)/2): Pólya degree 0 on one bank.
RELAXED = [[(1.0, (0, 0))], [(1.0, (1, 1))], [(0.5, (0, 1)), (0.5, (1, 0))]]
# Degree 1, by hand: (h₁ + h₂)·Σ h_i h_j C_ij has the coefficients C11, C11 + C12 + C21,
# C12 + C21 + C22, C22 of h₁³, h₁²h₂, h₁h₂², h₂³.
DEGREE_1 = [
    [(1.0, (0, 0))],
    [(1 / 3, (0, 0)), (1 / 3, (0, 1)), (1 / 3, (1, 0))],
    [(1 / 3, (0, 1)), (1 / 3, (1, 0)), (1 / 3, (1, 1))],
    [(1.0, (1, 1))],
]

#: b (with a = 2) either side of each degree's boundary (scripts/bench_stability.py prints them:
#: b* ≈ 3.00 at degree 0, 3.73 at 1–2, 3.97 at 3–4, 4.09 at 6, 4.16 at 8; 4.44 by brute force)
BENCHMARK = {0: (2.9, 3.1), 1: (3.6, 3.85), 3: (3.9, 4.05), 8: (4.1, 4.25)}


def test_polya_weights_by_hand():
    """Degree 1 over two rules, two factors: the multinomial weights of the comment above."""
    alphas, W = polya_weights(2, 2, 1)
    assert alphas == [(0, 3), (1, 2), (2, 1), (3, 0)]
    np.testing.assert_allclose(W, [[0, 0, 0, 1], [0, 1 / 3, 1 / 3, 1 / 3], [1 / 3, 1 / 3, 1 / 3, 0], [1, 0, 0, 0]])


def test_polya_degrees_0_and_1_are_the_hand_written_conditions_on_the_benchmark():
    """Degree 0 is Tanaka & Wang's relaxed condition and degree 1 its Pólya product, each written
    out by hand: the same verdict at every b of a grid across both boundaries."""
    for b in (2.5, 2.9, 3.1, 3.5, 3.85):
        loop = tanaka_wang(2.0, b)
        assert _pooled(loop, 0) == _by_hand(loop, RELAXED), b
        assert _pooled(loop, 1) == _by_hand(loop, DEGREE_1), b


@pytest.mark.parametrize("degree", sorted(BENCHMARK))
def test_the_benchmark_boundary_per_degree(degree):
    """Each degree certifies just inside its boundary and not just outside, as do the LMIs of the
    binomial theorem's coefficients written out by hand; the region grows with
    the degree and stays inside the brute-force bound (a common P at 201 points of the segment),
    and a certified P lets V fall at 10⁴ random states and weights."""
    inside, outside = BENCHMARK[degree]
    assert _pooled(tanaka_wang(2.0, inside), degree) and not _pooled(tanaka_wang(2.0, outside), degree)
    # the same verdicts from the coefficients written out with the binomial theorem
    assert _by_hand(tanaka_wang(2.0, inside), _binomial(degree))
    assert not _by_hand(tanaka_wang(2.0, outside), _binomial(degree))
    lower = [d for d in BENCHMARK if d < degree]
    if lower:  # the previous degree's boundary lies below this one's inside point
        assert _pooled_refused(tanaka_wang(2.0, inside), lower[-1])
    assert gridded_common_P(tanaka_wang(2.0, outside))  # Pólya's boundary is inside the exact one
    loop = tanaka_wang(8.0, inside)  # a is immaterial here: the gains place the same poles
    result = solve(polya_lmis(loop, whole_simplex(loop), degree), 2)
    assert result.feasible
    states = np.random.default_rng(0).uniform(-1, 1, (10_000, 2))
    h = np.random.default_rng(1).uniform(0, 1, (10_000, 1))
    C = combine(loop.vertices, [np.c_[h, 1 - h]] * 2)
    assert (np.einsum("ni,ij,nj->n", states, result.P, np.einsum("nij,nj->ni", C, states)) < 0).all()


def test_beyond_the_brute_force_bound_no_degree_certifies():
    loop = tanaka_wang(2.0, 4.6)
    assert not gridded_common_P(loop)
    assert all(_pooled_refused(loop, d) for d in (0, 2, 8))  # each a real infeasibility


def test_a_solver_failure_is_not_taken_for_an_infeasibility():
    """The negative tests' check can fail: a solver that does not run gives no verdict, which
    _refused does not count as a refusal (a bare "not feasible" would)."""
    loop = tanaka_wang(2.0, 4.6)
    failed = solve(polya_lmis(loop, whole_simplex(loop), 0), loop.order, solver="NO_SUCH_SOLVER")
    assert not failed.feasible and failed.status.startswith("solver failure")
    assert not _pooled_refused(loop, 0, solver="NO_SUCH_SOLVER") and _pooled_refused(loop, 0)


# --- loops that no family may certify --------------------------------------------------------


def _triangle_loop(C1: np.ndarray, C2: np.ndarray) -> PolytopicLoop:
    """One factor on x₁ ∈ [−1, 1]: h = (1 − |x₁|, |x₁|), constant beyond."""

    def weights(z: np.ndarray) -> list[np.ndarray]:
        r = np.clip(np.abs(z[:, :1]), 0.0, 1.0)
        return [np.c_[1 - r, r]]

    return PolytopicLoop(
        "toy", np.array([C1, C2]), (Factor("h", "h"),), weights, (0,), np.array([[-1.0, 1.0]]), True, True
    )


@pytest.mark.parametrize("name", list(CERTIFICATES))
def test_no_family_certifies_a_loop_unstable_at_a_weight_it_reaches(name):
    """Two Hurwitz vertices whose mean, reached at |x₁| = 0.5, is not (eigenvalues −1 ± a/2 by
    hand), and case b with its first gain reversed, unstable at x₁ = 0 where every weight sits on
    rule 1: no family may certify a set holding a state where the loop, at the weights it
    reaches there, is unstable (eigenvalues scanned over x₁)."""
    C1, C2 = np.array([[-1.0, 4.0], [0.0, -1.0]]), np.array([[-1.0, 0.0], [4.0, -1.0]])
    assert np.linalg.eigvals((C1 + C2) / 2).real.max() == pytest.approx(1.0)
    toy = _triangle_loop(C1, C2)
    np.testing.assert_allclose(toy.closed_loop(np.array([[0.5, 0.0]]))[0], (C1 + C2) / 2)
    case_b = _case("case_b", PendulumCase)
    reversed_b = pendulum_case.weighted_loop(case_b.model_copy(update={"F": [[-v for v in case_b.F[0]], case_b.F[1]]}))
    assert np.linalg.eigvals(reversed_b.closed_loop(np.zeros((1, 2)))[0]).real.max() > 0  # G111
    rng = np.random.default_rng(0)
    for loop in (toy, reversed_b):
        angles = np.linspace(-2.5, 2.5, 5001)
        C = loop.closed_loop(np.c_[angles, np.zeros_like(angles)])
        unstable = np.abs(angles[[np.linalg.eigvals(c).real.max() >= 0 for c in C]])
        result = run_family(loop, name, rng.uniform(-2, 2, (10_000, 2)))
        if result.certified and result.final.region is not None:  # a region: its x₁ reach must stop short
            extent = np.sqrt(result.final.region * np.linalg.inv(result.P)[0, 0])
            assert extent < unstable.min(), (loop.name, extent, unstable.min())
        else:
            assert not result.certified, (loop.name, result.result(loop))
            for attempt in result.attempts:  # each level refused by a real infeasibility, not a solver failure
                assert attempt.status == "infeasible" and _refused(attempt.certificate), (loop.name, attempt.status)


def test_the_sampled_check_catches_a_perturbed_p():
    """Case b's product-bound P passes at 10⁵ states; with its off-diagonal reversed (still
    positive definite) V̇ > 0 at some state, which the per-state formula of mimo.closed_loop
    confirms at the worst one, with the membership functions evaluated there afresh."""
    case = _case("case_b", PendulumCase)
    loop = pendulum_case.weighted_loop(case)
    states = np.random.default_rng(0).uniform([-2.8, -3.0], [2.8, 3.0], (100_000, 2))
    result = run_family(loop, "products", states)
    assert result.certified and result.final.sampled.passed
    P = result.P.copy()
    P[0, 1] = P[1, 0] = -P[0, 1]
    assert np.linalg.eigvalsh(P).min() > 0
    check = loop.sampled_check(P, states)
    assert not check.passed and check.violations > 0
    x = states[np.argmax(loop.decrease(P, states))]
    ts = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
    lower, upper = memberships(x[0], case.spread)
    C = closed_loop(ts, Weights(m_prime=case.m_prime, n_prime=case.n_prime), memberships(x[0], 0.0)[0], lower, upper)
    assert x @ (C.T @ P + P @ C) @ x > 0


def test_cells_bound_every_weight_they_cover():
    """Case d's cells: each factor's and each vertex's weight at 10⁴ random points of each cell
    lies within the cell's bounds (the pad covers what the grid between samples could miss)."""
    loop = chua_case.weighted_loop(_case("case_d", TsCase))
    rng = np.random.default_rng(0)
    for cell in weight_cells(loop, 8):
        z = rng.uniform(cell.box[:, 0], cell.box[:, 1], (10_000, 1))
        h = loop.weights(z)
        for f, lo, hi in zip(h, cell.lower, cell.upper):
            assert (f >= lo - 1e-12).all() and (f <= hi + 1e-12).all()
        g = np.einsum("ni,nj,nl->nijl", *h)
        assert (g >= cell.product_lower - 1e-12).all() and (g <= cell.product_upper + 1e-12).all()


def test_weights_that_change_outside_the_box_are_refused():
    loop = _triangle_loop(-np.eye(2), -np.eye(2))
    narrow = PolytopicLoop(
        "narrow", loop.vertices, loop.factors, loop.weights, (0,), np.array([[-0.5, 0.5]]), True, True
    )
    with pytest.raises(ValueError, match="weights change outside the premise box"):
        weight_cells(narrow, 1)


def test_slack_lmis_need_declared_slacks():
    from mrrsim.stability.lmi import Lmi, LmiProblem

    with pytest.raises(ValueError, match="slacks with no declared order"):
        LmiProblem([Lmi("x", lambda P, S: P - S, ("S",))], 2)


# --- the registry's contract over the cases -------------------------------------------------


def _case(name: str, schema):
    return validate(read_yaml(configs_dir() / "stability" / f"{name}.yaml"), schema, name)


#: Sec. 3.4's cases: name, module, schema
TS_CASES = (("b", pendulum_case, PendulumCase), ("c", car_case, TsCase), ("d", chua_case, TsCase))


def _case_loops() -> dict[str, tuple[PolytopicLoop, np.ndarray, object]]:
    """Each case's loop, the box its answers are sampled in, and C(x) by the case's own formula:
    siso.closed_loop (the rules substituted) for a, mimo.closed_loop ((3.108)) for b–d."""
    a = _case("case_a", SisoStabilityCase)
    loop, sets = loop_and_sets(a)
    w_a = Weights(a.m, a.n, a.tuning[0].m_prime, a.tuning[0].n_prime)
    box = tuple(a.state_box)
    out = {"a": (siso_loop(loop, sets, w_a, box), np.array([box, box]), lambda h: siso.closed_loop(loop, w_a, *h))}
    for name, module, schema in TS_CASES:
        case = _case(f"case_{name}", schema)
        ts, w = (
            TsLoop(np.array(case.A), np.array(case.b), np.array(case.F)),
            Weights(m_prime=case.m_prime, n_prime=case.n_prime),
        )
        weighted = module.weighted_loop(case)
        out[name] = (weighted, check_box(module.STATE_BOX, weighted), lambda h, ts=ts, w=w: closed_loop(ts, w, *h))
    return out


#: which cases each family certifies: the membership-function-aware ones all; those over the
#: whole simplex only case a, for b and d have an unstable vertex and c's vertices share no P.
CERTIFIES = {"vertex": "a", "polya": "a", "polya-mf": "abcd", "regional": "abcd", "products": "abcd"}


def test_every_certificate_family_is_sound_on_every_case():
    """Every family on every case: the verdict expected above; each certified answer's margins,
    recomputed with numpy at its P and slacks, are positive, and V falls at 10⁵ random states
    with the real weights, re-checked at 2 000 of them one by one with the case's own C(x)."""
    assert set(CERTIFICATES) == set(CERTIFIES)
    for case, (loop, box, own) in _case_loops().items():
        results = certify_loop(loop, box, np.random.default_rng(1))
        states = np.random.default_rng(2).uniform(box[:, 0], box[:, 1], (2000, len(box)))
        for name, result in results.items():
            assert result.certified == (case in CERTIFIES[name]), (case, name, result.result(loop))
            if not result.certified:
                continue
            final, P = result.final, result.P
            assert final.level.reach == 1.0 and final.region is None  # global: the box check below holds
            lmis, _ = CERTIFICATES[name].problem(loop, final.level)
            assert min(margins(lmis, P, final.certificate.slacks).values()) > 0
            assert final.sampled.trajectories == 100_000 and final.sampled.passed
            for x in states:
                C = own([h[0] for h in loop.factor_weights(x[None])])
                change = x @ (C.T @ P + P @ C) @ x if loop.continuous else (C @ x) @ P @ (C @ x) - x @ P @ x
                assert change < 0, (case, name, x)


def test_t1_controller_loops_are_certified_by_polya_on_one_bank_though_no_vertex_p_exists():
    """Cases b–d under the T1 controller on the plant's sets: q = w̲ = w̄, one bank. No P serves
    every G_ijl, yet Pólya degree 0 over the whole simplex (Tanaka & Wang's grouping by monomial)
    certifies each, and V falls at 10⁴ random states with mimo.closed_loop's C(x)."""
    for name, module, schema in TS_CASES:
        case = t1_case(_case(f"case_{name}", schema))
        loop = module.weighted_loop(case)
        assert len({f.bank for f in loop.factors}) == 1
        box = check_box(module.STATE_BOX, loop)
        states = np.random.default_rng(0).uniform(*box.T, size=(10_000, len(box)))
        assert _family_refused(run_family(loop, "vertex", states))
        polya = run_family(loop, "polya", states)
        assert polya.certified and polya.final.level.degree == 0, polya.result(loop)
        ts, P = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F)), polya.P
        for x in states[:2000]:
            C = closed_loop(ts, Weights(), *[h[0] for h in loop.factor_weights(x[None])])
            change = x @ (C.T @ P + P @ C) @ x if loop.continuous else (C @ x) @ P @ (C @ x) - x @ P @ x
            assert change < 0, (name, x)


def test_bad_loops_and_levels_are_refused():
    toy = _triangle_loop(-np.eye(2), -np.eye(2))
    with pytest.raises(ValueError, match=r"vertices must be \(r_1, …, r_2, n, n\) for 2 factors"):
        PolytopicLoop("x", toy.vertices, toy.factors * 2, toy.weights, (0,), toy.premise_box, True)
    with pytest.raises(ValueError, match="premise_box must hold"):
        PolytopicLoop("x", toy.vertices, toy.factors, toy.weights, (0,), np.array([[1.0, -1.0]]), True)
    shared = (Factor("a", "h"), Factor("b", "h"))
    with pytest.raises(ValueError, match="bank 'h' have different numbers of rules"):
        PolytopicLoop("x", np.zeros((2, 3, 2, 2)), shared, toy.weights, (0,), toy.premise_box, True)
    with pytest.raises(ValueError, match="per_axis must be ≥ 1"):
        weight_cells(toy, 0)
    with pytest.raises(ValueError, match="b = 0 leaves rule 2 uncontrollable"):
        tanaka_wang(2.0, 0.0)


def test_a_regional_certificate_holds_its_trajectories_where_no_global_one_exists():
    """Case b with its second gain at 0.3 of the thesis's: the loop is unstable at the weights of
    |x₁| ≥ 1.556 (eigenvalues of C(x) scanned), so no global family certifies it. The regional one
    does, in a sublevel set of V whose premise extent stays inside the box it bounded the weights
    on and short of the first unstable angle; V falls at 10⁵ states of it, and 24 trajectories of
    the TS loop from its boundary, integrated, never rise above it."""
    case = _case("case_b", PendulumCase)
    loop = pendulum_case.weighted_loop(case.model_copy(update={"F": [case.F[0], [0.3 * v for v in case.F[1]]]}))
    angles = np.linspace(0.0, 2.5, 2501)
    C = loop.closed_loop(np.c_[angles, np.zeros_like(angles)])
    first_unstable = angles[[np.linalg.eigvals(c).real.max() >= 0 for c in C]][0]
    assert 1.5 < first_unstable < loop.premise_box[0, 1]
    states = np.random.default_rng(0).uniform([-2.8, -3.0], [2.8, 3.0], (20_000, 2))
    for name in ("vertex", "polya", "polya-mf"):
        assert _family_refused(run_family(loop, name, states)), name
    result = run_family(loop, "regional", states)
    assert result.certified and result.final.level.reach < 1, result.result(loop)
    P, c = result.P, result.final.region
    extent = np.sqrt(c * np.linalg.inv(P)[0, 0])  # the largest |x₁| in {xᵀPx ≤ c}
    assert extent <= result.final.level.region(loop)[0, 1] + 1e-9 and extent < first_unstable
    assert result.final.sampled.trajectories == 20_000 and result.final.sampled.passed
    rng = np.random.default_rng(1)
    for direction in rng.normal(size=(24, 2)):
        x0 = direction * np.sqrt(0.999 * c / (direction @ P @ direction))
        run = solve_ivp(lambda t, x: loop.closed_loop(x[None])[0] @ x, (0.0, 3.0), x0, max_step=0.01, rtol=1e-9)
        V = np.einsum("it,ij,jt->t", run.y, P, run.y)
        assert V.max() <= V[0] * (1 + 1e-9) and V[-1] < 0.5 * V[0]

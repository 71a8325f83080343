"""Stability of the SISO IT2 TSK loop (Sec. 3.3): matrices against the thesis's printed ones,
the closed loop against (3.55) and (3.62) written out, certificates against Lyapunov theory,
the thesis's own P, and falsification by simulation."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.linalg import solve_discrete_lyapunov

from mrrsim.config import read_yaml, validate
from mrrsim.config.stability import SisoStabilityCase
from mrrsim.resources import configs_dir
from mrrsim.stability import (
    SisoLoop,
    TuningSearch,
    check,
    closed_loop,
    solve,
    thesis_closed_loop,
    thesis_lmis,
    vertex_lmis,
)
from mrrsim.stability.lmi import Lmi
from mrrsim.stability.siso import vertex_matrices
from mrrsim.stability.cases.siso import loop_and_sets
from mrrsim.stability.siso_sim import falsify_rules, falsify_weights, simulate
from mrrsim.stability.weights import Weights

CASE_A = SisoLoop(a=[[2.3, -2.0], [1.5, -1.0]], b=[0.7, 0.01], c=[[-0.9, -1.08], [1.4, -2.1]])
TABLE_3_1 = {
    (0.2, 0.2): [[24.691, -23.500], [-23.500, 44.044]],
    (0.32, 0.32): [[21.279, -20.197], [-20.197, 37.998]],
    (0.45, 0.38): [[16.645, -15.745], [-15.745, 29.746]],
}


def test_matrices_are_the_thesis_3_128_to_3_130():
    """A_i and B_il of (3.66) against the printed (3.128)-(3.130) (3 decimals). The printed B12 is
    b²c¹ and B21 is b¹c², the other way round from (3.66)'s labels."""
    np.testing.assert_allclose(CASE_A.A, [[[2.3, -2], [1, 0]], [[1.5, -1], [1, 0]]])
    B = CASE_A.B
    np.testing.assert_allclose(B[0, 0], [[-0.63, -0.756], [1, 0]], atol=5e-4)
    np.testing.assert_allclose(B[1, 0], [[-0.009, -0.011], [1, 0]], atol=5e-4)  # printed as B12
    np.testing.assert_allclose(B[0, 1], [[0.980, -1.470], [1, 0]], atol=5e-4)  # printed as B21
    np.testing.assert_allclose(B[1, 1], [[0.014, -0.021], [1, 0]], atol=5e-4)


def _one_step_by_hand(loop, m, n, m_p, n_p, fl, fu, vl, vu, x):
    """(3.55) into (3.62), written out: the loop's next state from the rules."""
    rules_u = loop.c @ x
    u = m_p * (vl @ rules_u) / vl.sum() + n_p * (vu @ rules_u) / vu.sum()
    rules_x = loop.a @ x + loop.b * u
    return m * (fl @ rules_x) / fl.sum() + n * (fu @ rules_x) / fu.sum()


def test_closed_loop_is_the_rules_substituted_and_3_69_differs_below_the_first_row():
    rng = np.random.default_rng(0)
    for _ in range(50):
        m, n, m_p, n_p = rng.uniform(0.05, 1.0, 4)
        fl, fu, vl, vu = (rng.uniform(0.01, 1, 2) for _ in range(4))
        x = rng.normal(size=2)
        C = closed_loop(CASE_A, Weights(m, n, m_p, n_p), fl, fu, vl, vu)
        assert (C @ x)[0] == pytest.approx(_one_step_by_hand(CASE_A, m, n, m_p, n_p, fl, fu, vl, vu, x), rel=1e-12)
        np.testing.assert_array_equal(C[1], [1.0, 0.0])  # the delay line shifts exactly
        T = thesis_closed_loop(CASE_A, Weights(m, n, m_p, n_p), fl, fu, vl, vu)
        np.testing.assert_allclose(T[0], C[0], rtol=1e-12)
        # (3.69) weights every shift row by m + n + (m + n)(m′ + n′), not by 1.
        np.testing.assert_allclose(T[1], [(m + n) * (1 + m_p + n_p), 0.0], rtol=1e-12)
    # ... so the two agree only where that weight is 1.
    m = n = 0.25
    m_p, n_p = 0.6, 0.4
    w = [np.array([0.3, 0.7])] * 4
    np.testing.assert_allclose(
        thesis_closed_loop(CASE_A, Weights(m, n, m_p, n_p), *w), closed_loop(CASE_A, Weights(m, n, m_p, n_p), *w)
    )


def test_closed_loop_is_the_convex_combination_of_the_vertex_matrices():
    rng = np.random.default_rng(1)
    vertices = vertex_matrices(CASE_A, Weights(0.1, 0.1, 0.3, 0.7))
    for _ in range(20):
        wl, wu, vl, vu = (rng.dirichlet(np.ones(2)) for _ in range(4))
        combined = sum(wl[i] * wu[j] * vl[l] * vu[q] * C for (i, j, l, q), C in vertices.items())
        np.testing.assert_allclose(
            closed_loop(CASE_A, Weights(0.1, 0.1, 0.3, 0.7), wl, wu, vl, vu), combined, atol=1e-14
        )


def test_vertex_certificate_agrees_with_lyapunov_theory_on_a_single_vertex():
    """With one plant and one controller rule the loop is linear: a P exists iff ρ(C) < 1."""
    for gain, stable in ((-0.3, True), (0.5, False)):
        loop = SisoLoop(a=[[1.2, -0.5]], b=[1.0], c=[[gain, 0.0]])
        C = vertex_matrices(loop, Weights(0.5, 0.5, 0.5, 0.5))[0, 0, 0, 0]
        assert (max(abs(np.linalg.eigvals(C))) < 1) == stable
        found = solve(vertex_lmis(loop, Weights(0.5, 0.5, 0.5, 0.5)), 2)
        assert found.feasible == stable
        if stable:  # the discrete Lyapunov equation's P passes the checker too
            P = solve_discrete_lyapunov(C.T, np.eye(2))
            assert check(vertex_lmis(loop, Weights(0.5, 0.5, 0.5, 0.5)), P).feasible
        else:
            assert found.status == "infeasible" and min(found.margins.values()) <= 0


def test_checker_margins_are_the_smallest_eigenvalues():
    P = np.array([[2.0, 0.5], [0.5, 1.0]])
    lmis = [Lmi("shifted", lambda P: P - 0.5 * np.eye(2))]
    found = check(lmis, P)
    assert found.margins["P"] == pytest.approx(np.linalg.eigvalsh(P)[0])
    assert found.margins["shifted"] == pytest.approx(np.linalg.eigvalsh(P)[0] - 0.5)
    with pytest.raises(ValueError, match="square"):
        check(lmis, np.ones((2, 3)))


@pytest.mark.slow
def test_the_thesis_p_satisfies_its_lmis_but_not_the_loop():
    """Table 3.1's P pass (3.85)-(3.87), as the thesis says; on the loop itself V = xᵀPx rises
    (falsified by simulation), while the vertex certificate's P makes it fall everywhere."""
    rng = np.random.default_rng(2)
    for (m_p, n_p), P in TABLE_3_1.items():
        P = np.array(P)
        assert check(thesis_lmis(CASE_A, Weights(0.1, 0.1, m_p, n_p)), P).feasible
        assert not check(vertex_lmis(CASE_A, Weights(0.1, 0.1, m_p, n_p)), P).feasible
        on_3_69 = falsify_weights(
            CASE_A, P, Weights(0.1, 0.1, m_p, n_p), (-3, 1), rng, form=thesis_closed_loop, trajectories=40
        )
        on_loop = falsify_weights(CASE_A, P, Weights(0.1, 0.1, m_p, n_p), (-3, 1), rng, trajectories=40)
        assert on_3_69.passed and not on_loop.passed
        vertex = solve(vertex_lmis(CASE_A, Weights(0.1, 0.1, m_p, n_p)), 2)
        assert vertex.feasible and falsify_weights(CASE_A, vertex.P, Weights(0.1, 0.1, m_p, n_p), (-3, 1), rng).passed


def test_solved_thesis_p_for_table_3_1_and_every_margin_positive():
    for m_p, n_p in TABLE_3_1:
        found = solve(thesis_lmis(CASE_A, Weights(0.1, 0.1, m_p, n_p)), 2)
        assert found.feasible and found.P is not None and np.trace(found.P) == pytest.approx(1)
        assert min(found.margins.values()) > 0 and found.binding in found.margins
        assert len(found.margins) == 1 + 3 * 3 + 8 * 6 + 10 * 9


@pytest.mark.slow
def test_dpp_search_gives_the_same_verdicts_as_solving_afresh():
    for certificate, make_lmis in (("vertex", vertex_lmis), ("thesis", thesis_lmis)):
        search = TuningSearch(CASE_A, Weights(0.1, 0.1), certificate)
        for m_p, n_p in itertools.product((0.176, 0.5), (0.149, 1.299)):
            assert search.solve(m_p, n_p).feasible == solve(make_lmis(CASE_A, Weights(0.1, 0.1, m_p, n_p)), 2).feasible
    with pytest.raises(ValueError, match="certificate"):
        TuningSearch(CASE_A, Weights(0.1, 0.1), "lucky")


def test_solver_failure_is_told_apart_from_infeasibility():
    failed = solve(vertex_lmis(CASE_A, Weights(0.1, 0.1, 0.2, 0.2)), 2, solver="NO_SUCH_SOLVER")
    assert failed.status.startswith("solver failure") and not failed.feasible and failed.P is None
    infeasible = solve(vertex_lmis(CASE_A, Weights(0.1, 0.1, 0.5, 1.299)), 2)
    assert infeasible.status == "infeasible"


def test_bad_loops_are_rejected():
    with pytest.raises(ValueError, match="one gain per plant rule"):
        SisoLoop(a=[[1.0, 0.0]], b=[1.0, 2.0], c=[[0.1, 0.1]])
    with pytest.raises(ValueError, match="order"):
        SisoLoop(a=[[1.0, 0.0]], b=[1.0], c=[[0.1, 0.1, 0.1]])
    with pytest.raises(ValueError, match="finite"):
        SisoLoop(a=[[np.nan, 0.0]], b=[1.0], c=[[0.1, 0.1]])


def test_case_a_loop_from_its_rules_settles_and_its_certificate_survives_falsification():
    case = validate(read_yaml(configs_dir() / "stability" / "case_a.yaml"), SisoStabilityCase, "case_a")
    loop, sets = loop_and_sets(case)
    lower, upper = sets.plant_rules.firing_interval(np.array([0.5, -1.0]))
    assert (lower <= upper).all() and (lower > 0).all()
    # The core's rule base against the product of each rule's grades by hand (3.56)–(3.57).
    for k, got in enumerate((lower, upper)):
        hand = [np.prod([float(s.interval(x)[k]) for s, x in zip(rule, (0.5, -1.0))]) for rule in sets.plant]
        np.testing.assert_allclose(got, hand, rtol=1e-15)
    x = simulate(loop, sets, Weights(case.m, case.n, 0.2, 0.2), case.history, 40)
    assert x[:2].tolist() == [0.1, 0.01] and abs(x[-5:]).max() < 1e-6  # Fig. 3.3: settles within ~15 samples
    P = solve(vertex_lmis(loop, Weights(case.m, case.n, 0.2, 0.2)), 2).P
    result = falsify_rules(
        loop, sets, P, Weights(case.m, case.n, 0.2, 0.2), case.state_box, np.random.default_rng(3), 30
    )
    assert result.passed and result.worst_ratio < 1


@pytest.mark.slow
def test_stability_command_prints_table_3_1_and_writes_plots(tmp_path, mrrsim_cli, capsys):
    out = mrrsim_cli(
        "stability",
        str(configs_dir() / "stability" / "case_a.yaml"),
        "--logs",
        str(tmp_path / "a"),
        "--set",
        "grid.points=2",
        "--set",
        "trajectories=20",
    )
    assert out.returncode == 0, out.stderr
    assert "| 0.2 | 0.2 | [24.691 -23.500; -23.500 44.044] | feasible |" in out.stdout
    pendulum = mrrsim_cli(  # without the 24-angle sweep, which test_case_b_reproduces_table_3_2_qualitatively runs
        "stability",
        str(configs_dir() / "stability" / "case_b.yaml"),
        "--logs",
        str(tmp_path / "b"),
        "--set",
        "angle_sweep=0",
    )
    assert pendulum.returncode == 0 and "| IT2 | 0.52 / 0.82 | 0.49 / 0.90 |" in pendulum.stdout, pendulum.stderr
    assert len(list((tmp_path / "b").glob("*/*.png"))) == 4  # Figs. 3.6–3.7 and the certificate's V
    (directory,) = (tmp_path / "a").iterdir()
    assert {p.name for p in directory.iterdir()} == {"report.md", "case_a_response.png", "case_a_certified.png"}
    from mrrsim.cli import main  # the same entry point in-process, for the refusals

    assert main(["stability", str(configs_dir() / "stability" / "case_a.yaml"), "--set", "b=[0.7]"]) == 2
    bad = capsys.readouterr().err
    assert "b has 1 gains for 2 plant rules" in bad and "Traceback" not in bad
    assert main(["stability", str(configs_dir() / "paper_handtuned.yaml")]) == 2
    assert "is not a stability case" in capsys.readouterr().err


# --- Sec. 3.4: T1 TS plant, IT2 TS controller --------------------------------------------

from mrrsim.stability.mimo import (  # noqa: E402
    TsLoop,
    continuous_lmis,
    discrete_lmis,
    reduced_closed_loop,
    reduced_set,
    vertex_set,
)
from mrrsim.stability.mimo import closed_loop as ts_closed_loop  # noqa: E402

PENDULUM_A = [[[0, 1], [17.3118, 0]], [[0, 1], [9.3696, 0]]]
PENDULUM_B = [[0, -0.1765], [0, -0.0052]]
P_3_138 = np.array([[0.6219, 0.0852], [0.0852, 0.0324]])


def _random_ts(rng, r=3, n=2):
    return TsLoop(A=rng.normal(size=(r, n, n)), b=rng.normal(size=(r, n)), F=rng.normal(size=(r, n)))


def test_g_and_the_reduced_set_of_3_110_and_3_114():
    rng = np.random.default_rng(4)
    for r in (2, 3):
        loop = _random_ts(rng, r)
        G = loop.G(Weights(m_prime=0.3, n_prime=0.8))
        for i, j, l in itertools.product(range(r), repeat=3):
            by_hand = loop.A[i] + 0.3 * loop.b[i] @ loop.F[j] + 0.8 * loop.b[i] @ loop.F[l]
            np.testing.assert_allclose(G[i, j, l], by_hand, atol=1e-12)
        H = reduced_set(loop, Weights(m_prime=0.3, n_prime=0.8))
        assert len(H) == r * (r * r + 1) // 2 and len(vertex_set(loop, Weights(m_prime=0.3, n_prime=0.8))) == r**3
        # The H_t see m′ and n′ only through m′ + n′.
        for a, b in zip(H.values(), reduced_set(loop, Weights(m_prime=0.9, n_prime=0.2)).values()):
            np.testing.assert_allclose(a, b, atol=1e-12)


def test_the_reduced_set_reproduces_3_108_only_for_symmetric_weights():
    rng = np.random.default_rng(5)
    loop = _random_ts(rng)
    q, wl, wu = (rng.uniform(0.05, 1, 3) for _ in range(3))
    exact = ts_closed_loop(loop, Weights(m_prime=0.4, n_prime=0.7), q, wl, wu)
    G, g = loop.G(Weights(m_prime=0.4, n_prime=0.7)), np.einsum("i,j,l->ijl", q / q.sum(), wl / wl.sum(), wu / wu.sum())
    np.testing.assert_allclose(exact, np.einsum("ijl,ijlnk->nk", g, G), atol=1e-12)  # a convex combination
    assert not np.allclose(
        reduced_closed_loop(loop, Weights(m_prime=0.4, n_prime=0.7), q, wl, wu), exact
    )  # IT2 weights: (3.117) ≠ (3.108)
    even = np.ones(3)
    np.testing.assert_allclose(
        reduced_closed_loop(loop, Weights(m_prime=0.4, n_prime=0.7), even, even, even),
        ts_closed_loop(loop, Weights(m_prime=0.4, n_prime=0.7), even, even, even),
    )
    # T1 weights too (w̲ = w̄ = q = (0.3, 0.7) on two rules): g₁₂₂ = 0.3·0.7·0.7 = 0.147 but
    # g₂₁₁ = 0.7·0.3·0.3 = 0.063, so pairing G₁₂₂ with G₂₁₁ at equal weight is not (3.108).
    two = _random_ts(np.random.default_rng(6), r=2)
    t1 = np.array([0.3, 0.7])
    g = np.einsum("i,j,l->ijl", t1, t1, t1)
    assert (g[0, 1, 1], g[1, 0, 0]) == pytest.approx((0.147, 0.063))
    assert not np.allclose(
        reduced_closed_loop(two, Weights(m_prime=0.4, n_prime=0.7), t1, t1, t1),
        ts_closed_loop(two, Weights(m_prime=0.4, n_prime=0.7), t1, t1, t1),
    )


def test_ts_lmis_agree_with_lyapunov_theory_on_one_rule():
    for gain, stable in ((-2.0, True), (1.0, False)):
        loop = TsLoop(A=[[[0.0, 1.0], [-1.0, -0.5]]], b=[[0.0, 1.0]], F=[[gain, gain]])
        H = vertex_set(loop, Weights(m_prime=0.5, n_prime=0.5))
        assert (np.linalg.eigvals(H["G111"]).real.max() < 0) == stable
        assert solve(continuous_lmis(H), 2).feasible == stable
        D = {k: np.eye(2) + 0.05 * v for k, v in H.items()}  # Euler discretisation: Schur iff Hurwitz for small steps
        assert solve(discrete_lmis(D), 2).feasible == stable


def test_case_b_p_3_138_fits_the_reduced_set_with_the_pole_placed_gain():
    """(3.136) prints f² = [2551.6, 0.7640]; pole placement at e1 = e2 = −2 (as the text says) needs
    [2551.6, 764.0]. With that gain the thesis's P (3.138) satisfies the reduced continuous LMIs
    (3.137) and our own P is close to it; with the printed one it does not. The sound vertex set
    is infeasible: its vertex G211 (plant rule 2 under controller rule 1) is itself unstable."""
    printed = TsLoop(A=PENDULUM_A, b=PENDULUM_B, F=[[120.6667, 22.6667], [2551.6, 0.7640]])
    placed = TsLoop(A=PENDULUM_A, b=PENDULUM_B, F=[[120.6667, 22.6667], [2551.6, 764.0]])
    np.testing.assert_allclose(np.linalg.eigvals(placed.A[1] + placed.b[1] @ placed.F[1]).real, [-2, -2], atol=0.25)
    assert not check(continuous_lmis(reduced_set(printed, Weights(m_prime=1.0, n_prime=0.9))), P_3_138).feasible
    assert check(continuous_lmis(reduced_set(placed, Weights(m_prime=1.0, n_prime=0.9))), P_3_138).feasible
    ours = solve(continuous_lmis(reduced_set(placed, Weights(m_prime=1.0, n_prime=0.9))), 2)
    np.testing.assert_allclose(ours.P * P_3_138[0, 0] / ours.P[0, 0], P_3_138, atol=0.006)
    vertices = vertex_set(placed, Weights(m_prime=1.0, n_prime=0.9))
    assert np.linalg.eigvals(vertices["G211"]).real.max() > 0
    assert solve(continuous_lmis(vertices), 2).status == "infeasible"


def test_bad_ts_loops_are_rejected():
    with pytest.raises(ValueError, match="square"):
        TsLoop(A=np.zeros((2, 2, 3)), b=np.zeros((2, 2)), F=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="inputs"):
        TsLoop(A=np.zeros((2, 2, 2)), b=np.zeros((2, 2)), F=np.zeros((3, 2)))


# --- Example 1 case b: the inverted pendulum ------------------------------------------------

from scipy.linalg import expm  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

from mrrsim.config.stability import PendulumCase  # noqa: E402
from mrrsim.stability.pendulum import Pendulum, memberships, respond, responses, ts_control  # noqa: E402
from mrrsim.stability.cases.pendulum import analyse as analyse_pendulum  # noqa: E402
from mrrsim.stability.cases.pendulum import sweep_angles  # noqa: E402


def test_nonlinear_controller_places_the_linearised_poles_at_e1_e2():
    """Central differences of the closed loop (3.132)+(3.133) at the origin: eigenvalues e1, e2."""
    plant, h = Pendulum(), 1e-6
    f = lambda x: plant.derivative(x, plant.nonlinear_control(x, -2.0, -3.0))  # noqa: E731
    J = np.column_stack([(f(np.eye(2)[k] * h) - f(-np.eye(2)[k] * h)) / (2 * h) for k in range(2)])
    np.testing.assert_allclose(sorted(np.linalg.eigvals(J).real), [-3.0, -2.0], atol=1e-5)


def test_memberships_partition_and_bracket():
    for x1 in np.linspace(-1.5, 1.5, 31):
        lower, upper = memberships(x1, 0.0)
        np.testing.assert_allclose(lower, upper)
        assert lower.sum() == pytest.approx(1.0)
        lower, upper = memberships(x1, 0.2)
        assert (lower <= upper + 1e-15).all() and (lower >= 0).all() and (upper <= 1).all()


def test_rise_and_settling_times_against_the_linearised_solution():
    """At 1 mrad the linear controller's loop is linear: x₁(t) and the 90 %/10 % crossings match
    expm of the linearisation, root-found independently."""
    plant, F = Pendulum(), np.array([120.6667, 22.6667])
    response = respond(plant, lambda x: F @ x, 0.001, duration=6.0)
    a, m, l, g = plant.a, plant.m, plant.l, plant.g
    D = 4 * l / 3 - a * m * l
    K = np.array([[0.0, 1.0], [(g - a * F[0]) / D, -a * F[1] / D]])
    x1 = lambda t: (expm(K * t) @ [0.001, 0.0])[0]  # noqa: E731
    for t in (0.5, 1.0, 2.0):
        assert response.x1[int(round(t / 0.001))] == pytest.approx(x1(t), rel=1e-4)
    t90, t10 = brentq(lambda t: x1(t) - 0.0009, 0, 3), brentq(lambda t: x1(t) - 0.0001, 0, 6)
    assert response.rise == pytest.approx(t10 - t90, abs=2e-3)
    assert response.settling == pytest.approx(brentq(lambda t: x1(t) - 0.00002, 1, 6), abs=2e-3)


@pytest.mark.slow
def test_case_b_reproduces_table_3_2_qualitatively():
    """The linear controller loses the pendulum beyond 0.7854 rad; T1, nonlinear and IT2 hold it
    at every angle; the IT2 controller rises faster than T1 everywhere (the thesis's claim)."""
    case = validate(read_yaml(configs_dir() / "stability" / "case_b.yaml"), PendulumCase, "case_b")
    report = analyse_pendulum(case)
    linear, t1, nonlinear, it2 = (report.responses[k] for k in ("linear", "T1", "nonlinear", "IT2"))
    assert [r.stable for r in linear] == [True, False, False]
    assert all(r.stable for r in t1 + nonlinear + it2)
    assert all(b.rise < a.rise for a, b in zip(t1, it2))
    assert linear[0].rise == pytest.approx(1.72, abs=0.05)  # the thesis's linear rise time
    assert report.certificates.reduced.feasible and report.certificates.thesis_P_reduced.feasible
    vertex = report.certificates.vertex  # refused by a real infeasibility: solved, best margin ≤ 0
    assert vertex.status == "infeasible" and vertex.solver_status == "optimal" and min(vertex.margins.values()) <= 0
    # Fig. 3.7's "all x₁(0) in (0, π/2)" on the 24-angle sweep: T1, nonlinear and IT2 settle from
    # every angle; the linear loop from none at or past Table 3.2's unstable 0.873 rad.
    angles = sweep_angles(case)
    assert len(angles) == 24 and 0 < angles[0] and angles[-1] < np.pi / 2
    assert all(all(report.sweep[k]) for k in ("T1", "nonlinear", "IT2"))
    assert report.sweep["linear"][0] and not any(ok for a, ok in zip(angles, report.sweep["linear"]) if a >= 0.873)
    assert "- IT2: 24 of 24" in report.markdown()


def test_a_batch_of_angles_responds_as_each_angle_alone():
    """responses integrates a batch of initial angles at once (with one step size for all); each
    angle alone is the check: the same verdicts and the same rise and settling times to 1e-3 s. The
    linear loop settles from the small angles and falls from the large ones (Table 3.2), IT2 holds all."""
    case = validate(read_yaml(configs_dir() / "stability" / "case_b.yaml"), PendulumCase, "case_b")
    plant, F = Pendulum(), np.array(case.F)
    angles = [0.2, 0.9, 1.4]
    linear = lambda x: F[0] @ x  # noqa: E731
    it2 = ts_control(F, Weights(m_prime=case.m_prime, n_prime=case.n_prime), case.spread)
    for control, stable in ((linear, [True, False, False]), (it2, [True] * 3)):
        batch = responses(plant, control, angles, case.duration)
        alone = [respond(plant, control, a, case.duration) for a in angles]
        assert [r.stable for r in batch] == [r.stable for r in alone] == stable
        for b, a in zip(batch, alone):
            if a.stable:
                assert b.rise == pytest.approx(a.rise, abs=1e-3) and b.settling == pytest.approx(a.settling, abs=1e-3)
            else:
                assert abs(abs(b.x1[-1]) - np.pi / 2) < 0.05 and abs(len(b.t) - len(a.t)) <= 2  # ends where it fell


# --- Example 2, cases c and d ---------------------------------------------------------------

from mrrsim.config.stability import TsCase  # noqa: E402
from mrrsim.stability.cases import car as car_case  # noqa: E402
from mrrsim.stability.cases import chua as chua_case  # noqa: E402

CHECK_3_144 = {  # HᵀPH − P as the thesis prints them, by the H they belong to
    "G111": [[-85.369, -3.659], [-3.659, -1.125]],
    "(G112+G121)/2": [[-8.077, 1.650], [1.650, -0.765]],
    "(G122+G211)/2": [[-68.788, -4.033], [-4.033, -0.765]],
    "(G212+G221)/2": [[-123.637, -9.714], [-9.714, -0.765]],
    "G222": [[-48.296, -4.325], [-4.325, -0.3880]],
}


def _ts_case(name: str) -> TsCase:
    return validate(read_yaml(configs_dir() / "stability" / f"{name}.yaml"), TsCase, name)


def test_case_c_reproduces_3_142_to_3_144():
    """Our H_t are the printed ones (H5's second row aside, see the config), and the thesis's P
    gives exactly its printed HᵀPH − P (3.144) for all five."""
    case = _ts_case("case_c")
    report = car_case.analyse(case)
    H, P = report.certificates.H, np.array(case.thesis_P)
    for name, printed in case.thesis_H.items():
        rows = slice(0, 1) if name == "G222" else slice(None)
        np.testing.assert_allclose(H[name][rows], np.array(printed)[rows], atol=1.5e-4)
    for name, printed in CHECK_3_144.items():
        np.testing.assert_allclose(H[name].T @ P @ H[name] - P, printed, atol=2e-3)
    assert report.certificates.thesis_P_reduced.feasible and report.certificates.reduced.feasible
    for run in report.runs.values():  # both controllers bring the car to x₀ = x₁ = 0 within the limit
        assert run.settling is not None and np.abs(run.u).max() <= np.pi / 3 + 1e-12


@pytest.mark.slow
def test_case_d_p_3_150_and_both_controllers_stop_the_oscillation():
    case = _ts_case("case_d")
    report = chua_case.analyse(case)
    c = report.certificates
    assert c.thesis_P_reduced.feasible and c.reduced.feasible
    np.testing.assert_allclose(c.reduced.P * case.thesis_P[0][0] / c.reduced.P[0, 0], case.thesis_P, atol=0.06)
    for run in report.runs.values():
        before = run.x[(run.t > 10) & (run.t < case.control_on), 0]
        assert np.ptp(before) > 5  # oscillating before the switch-on (Fig. 3.14)
        assert abs(run.x[-1]).max() < 1e-3 and run.settling is not None
    assert report.runs["IT2"].settling < report.runs["T1"].settling  # the thesis's ordering


def test_chua_resistor_is_the_piecewise_line_of_3_148():
    assert chua_case.resistor(0.5) == pytest.approx(-1.0)
    assert chua_case.resistor(1.0) == pytest.approx(-2.0) and chua_case.resistor(-1.0) == pytest.approx(2.0)
    assert chua_case.resistor(3.0) == pytest.approx(0.1 * 3 - 2.1)  # slope Gb outside ±E, continuous at E
    assert chua_case.sector_slopes(np.array(case_d_A()))[0] == pytest.approx(-2.0, abs=1e-3)


def case_d_A():
    return _ts_case("case_d").A


# --- Proposition 1, bounds, Algorithm 2 -----------------------------------------------------

from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from mrrsim.fuzzy import wu_mendel, wu_mendel_weights  # noqa: E402
from mrrsim.stability.bounds import tuning_bounds  # noqa: E402
from mrrsim.stability.cases.siso import algorithm2, ise  # noqa: E402


@given(st.integers(2, 8), st.integers(0, 2**31))
def test_proposition_1_wu_mendel_output_is_m_lower_plus_n_upper(rules, seed):
    """Y_WM (the fuzzy core's Wu–Mendel bounds) equals m(x)Y̲ + n(x)Ȳ with Proposition 1's m, n."""
    rng = np.random.default_rng(seed)
    upper = rng.uniform(0.05, 1, rules)
    lower = upper * rng.uniform(0.1, 1, rules)
    y = rng.normal(size=rules)
    m, n = wu_mendel_weights(lower, upper, y)
    mixed = m * (lower @ y) / lower.sum() + n * (upper @ y) / upper.sum()
    assert float(mixed) == pytest.approx(float(wu_mendel(lower, upper, y).y), rel=1e-9, abs=1e-12)
    same_m, same_n = wu_mendel_weights(upper, upper, y)  # no uncertainty: m = n = ½
    assert float(same_m) == pytest.approx(0.5) and float(same_n) == pytest.approx(0.5)


def test_tuning_bounds_contain_every_sampled_m_and_n_and_tighten_with_the_tolerance():
    case = validate(read_yaml(configs_dir() / "stability" / "case_a.yaml"), SisoStabilityCase, "case_a")
    loop, sets = loop_and_sets(case)
    box = np.array([case.state_box] * 2)
    firing = sets.controller_rules.firing_interval
    loose, tight = (tuning_bounds(loop.c, firing, box, 21, tol) for tol in (0.01, 0.05))
    assert loose.excluded < tight.excluded
    assert loose.m[0] <= tight.m[0] <= tight.m[1] <= loose.m[1]
    rng = np.random.default_rng(6)
    for state in rng.uniform(*case.state_box, size=(200, 2)):
        lower, upper = sets.controller_rules.firing_interval(state)
        y = loop.c @ state
        if min(abs(lower @ y / lower.sum()), abs(upper @ y / upper.sum())) > 0.3:  # far from the excluded zeros
            m, n = wu_mendel_weights(lower, upper, y)
            assert loose.m[0] - 0.05 <= m <= loose.m[1] + 0.05 and loose.n[0] - 0.05 <= n <= loose.n[1] + 0.05
    with pytest.raises(ValueError, match="box"):
        tuning_bounds(loop.c, firing, np.array([[1.0, -1.0], [0.0, 1.0]]))


def test_algorithm2_picks_the_feasible_point_of_least_ise():
    case = validate(read_yaml(configs_dir() / "stability" / "case_a.yaml"), SisoStabilityCase, "case_a")
    loop, sets = loop_and_sets(case)
    grid_mp, grid_np = np.array([0.2, 0.45]), np.array([0.2, 1.299])
    feasible, best = algorithm2(loop, sets, case, "vertex", grid_mp, grid_np)
    expected = {
        (m_p, n_p): ise(simulate(loop, sets, Weights(case.m, case.n, m_p, n_p), case.history, case.steps))
        for r, n_p in enumerate(grid_np)
        for k, m_p in enumerate(grid_mp)
        if solve(vertex_lmis(loop, Weights(case.m, case.n, m_p, n_p)), 2).feasible
    }
    assert int(feasible.sum()) == len(expected) and 0 < len(expected) < 4
    assert (best[0], best[1]) == min(expected, key=expected.get)


# --- Chapter 4's UUB condition ----------------------------------------------------------------

import mujoco  # noqa: E402

from mrrsim.config import standard_robot  # noqa: E402
from mrrsim.robot import build  # noqa: E402
from mrrsim.robot.bounds import dynamics_bounds  # noqa: E402
from mrrsim.stability.uub import PlantBounds, uub  # noqa: E402


def test_uub_a_and_b_by_hand():
    """(4.47)-(4.48) with round numbers: A = −10 + 2·2 + 1 = −5, B = 2·2 + 1·1 + 0.5 + 3 + 0.1 + 0.2 = 8.8."""
    result = uub(PlantBounds(2.0, 1.0, 0.5, 3.0), [20.0, 20.0], [10.0, 10.0], 1.0, 2.0, 0.1, 0.2)
    assert result.A == pytest.approx(-5.0) and result.B == pytest.approx(8.8) and result.bounded
    assert result.R == pytest.approx(1.76) and result.error_bound == pytest.approx(0.88)
    unbounded = uub(PlantBounds(2.0, 1.0, 0.5, 3.0), [200.0, 200.0], [10.0, 10.0], 1.0, 2.0)
    assert not unbounded.bounded and unbounded.R is None
    with pytest.raises(ValueError, match="positive"):
        uub(PlantBounds(2.0, 1.0, 0.5, 3.0), [20.0, 0.0], [10.0, 10.0], 1.0, 2.0)


def test_dynamics_bounds_hold_at_random_poses_and_match_the_model():
    """‖M(q)‖ ≤ M_B and ‖G(q)‖ ≤ G_B at random q; gravity is 0 with vertical axes (parallel) and at
    least the payload's m·g·L = 6.8·9.81·0.35 N·m with horizontal ones (perpendicular)."""
    rng = np.random.default_rng(7)
    for name in ("parallel", "perpendicular"):
        model = build(standard_robot(name))[0]
        b = dynamics_bounds(model, points=13)
        data, full = mujoco.MjData(model), np.zeros((model.nv, model.nv))
        for q in rng.uniform(-np.pi, np.pi, (30, 2)):
            data.qpos[:], data.qvel[:] = q, 0.0
            mujoco.mj_forward(model, data)
            mujoco.mj_fullM(model, data, full)
            assert np.linalg.norm(full, 2) <= b.M_B * 1.02 and np.linalg.norm(data.qfrc_bias) <= b.G_B * 1.02 + 1e-9
        assert b.F_B == pytest.approx(model.dof_damping.max())
        assert b.K_B == pytest.approx(np.linalg.norm(model.dof_frictionloss))
        if name == "parallel":
            assert b.G_B == pytest.approx(0.0, abs=1e-9)
        else:
            assert b.G_B >= 6.8 * 9.81 * 0.35


def test_uub_command_reports_both_robots(mrrsim_cli):
    out = mrrsim_cli("stability", "--uub", str(configs_dir() / "paper_handtuned.yaml"))
    assert out.returncode == 0, out.stderr
    assert "| parallel |" in out.stdout and "| perpendicular |" in out.stdout and "A (4.47)" in out.stdout


# --- Algorithm 1 ------------------------------------------------------------------------------

from mrrsim.fuzzy.identification import algorithm1, least_squares, regressors  # noqa: E402


def test_algorithm1_recovers_a_plant_up_to_the_scale_of_m_and_n():
    """Data from case a's plant rule sets with affine consequents, m = 0.3, n = 0.6: Algorithm 1
    finds zero error at the true ratio m/(m+n) with the true θ, and the same zero error at twice
    (m, n) with θ/2 — only the ratio is identifiable."""
    case = validate(read_yaml(configs_dir() / "stability" / "case_a.yaml"), SisoStabilityCase, "case_a")
    _, sets = loop_and_sets(case)
    rng = np.random.default_rng(8)
    x = rng.uniform(*case.state_box, size=(300, 2))
    firing = [sets.plant_rules.firing_interval(s) for s in x]
    fl, fu = np.array([f[0] for f in firing]), np.array([f[1] for f in firing])
    theta = np.array([0.5, -0.2, 2.3, 1.5, -2.0, -1.0])  # [a¹₀, a²₀, a¹₁, a²₁, a¹₂, a²₂]
    phi_l, phi_u = regressors(fl, fu, x)
    y = (0.3 * phi_l + 0.6 * phi_u) @ theta
    m, n, found, error, errors = algorithm1(phi_l, phi_u, y, np.linspace(0.1, 0.5, 5), np.linspace(0.2, 1.0, 5))
    assert error < 1e-20 and m / (m + n) == pytest.approx(1 / 3)
    np.testing.assert_allclose(found * (m / 0.3), theta, rtol=1e-8)
    doubled, doubled_error = least_squares(phi_l, phi_u, y, 0.6, 1.2)
    assert doubled_error < 1e-20 and np.allclose(doubled, theta / 2)
    assert errors.max() > 1e-3  # a wrong ratio does not fit
    with pytest.raises(ValueError, match="firing strengths"):
        regressors(fl, fu[:, :1], x)


@pytest.mark.slow
def test_bad_stability_configs_name_what_is_wrong(mrrsim_cli, capsys):
    """The installed console script for the first; the same entry point in-process for the rest."""
    from mrrsim.cli import main

    folder = configs_dir() / "stability"
    out = mrrsim_cli("stability", str(folder / "case_d.yaml"), "--set", "A=[[[1,2]],[[1,2]]]")
    assert out.returncode == 2 and "A must hold square matrices" in out.stderr and "Traceback" not in out.stderr
    for name, setting, message in (
        ("case_b", "F=[[1,2],[3]]", "F must be a rectangular array"),
        ("case_c", "b=[[[1],[0]]]", "A, b and F need one entry per rule"),
        ("case_a", "plant_sets.0.0.sigma_lower=3", "sigma_lower 3.0 exceeds sigma_upper"),
    ):
        assert main(["stability", str(folder / f"{name}.yaml"), "--set", setting]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err


def test_chua_transients_by_hand():
    """x₁ = 1 − 2t until it reaches −0.2 at t = 0.6 s, then −0.2: rise 90 % → 10 % from t = 0.05 to
    0.45 s, never settles into 2 %, overshoot 20 %; from −1 mirrored, the same; a monotone
    approach has none."""
    t = np.arange(0.0, 3.0, 0.001)
    x1 = np.maximum(1 - 2 * t, -0.2)
    rise, settling, overshoot = chua_case.transients(t, x1)
    assert rise == pytest.approx(0.4, abs=2e-3) and settling is None and overshoot == pytest.approx(20.0)
    assert chua_case.transients(t, -x1)[2] == pytest.approx(20.0)
    assert chua_case.transients(t, np.exp(-t))[2] == 0.0

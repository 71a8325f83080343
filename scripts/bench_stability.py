"""Benchmark the LMI work of Chapter 3: each case's solves, and Algorithm 2 on a 40 × 40 grid.

    python scripts/bench_stability.py [--repeats 5] [--grid 40]

1. For each of cases a–d (configs/stability/), the median wall time of solving each
   certificate at the case's tuning with cvxpy + Clarabel (problem built and solved afresh):
   case a's (3.85)–(3.87) and its vertex LMIs at (m′, n′) = (0.2, 0.2); cases b–d's reduced set
   H_t and vertex set of all G_ijl. Target: under 2 s each.
2. Algorithm 2 for case a over a uniform grid × grid of (m′, n′) in the thesis's bounds, for
   each certificate: one DPP problem re-solved per point, plus the transient criterion for the
   feasible points. Target: under 60 s on 2 cores.
3. Every certificate family (mrrsim.stability.families) on cases a–d, each level it tries (Pólya
   degree, cells) built, solved and checked at 10⁵ states, one run each, for the IT2 loop and
   the T1 controller's ("b T1"); and on case b with its
   first gain reversed (unstable at x₁ = 0), which nothing certifies, so that every level up to
   the cap runs; and on case b with its second gain at 0.3, where only the regional family
   certifies. Target: every level under 60 s (a family stops escalating at a level that takes
   longer).
4. The Tanaka & Wang benchmark (mrrsim.stability.benchmarks): the boundary b* in b (a = 2) per
   Pólya degree and by brute force (a common P at 201 weights), and the feasibility region over
   an (a, b) grid for several degrees.
"""

from __future__ import annotations

import argparse
import time

import cvxpy
import numpy as np

from _timing import machine, median_time

from mrrsim.config import read_yaml, validate
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.resources import configs_dir
from mrrsim.stability.cases import car as car_case
from mrrsim.stability.cases import chua as chua_case
from mrrsim.stability.cases import pendulum as pendulum_case
from mrrsim.stability.benchmarks import gridded_common_P, tanaka_wang
from mrrsim.stability.cells import whole_simplex
from mrrsim.stability.families import CERTIFICATES, TIME_CAP_S, run_family
from mrrsim.stability.lmi import solve
from mrrsim.stability.mimo import TsLoop, continuous_lmis, discrete_lmis, reduced_set, vertex_set
from mrrsim.stability.polya import polya_lmis
from mrrsim.stability.siso import thesis_lmis, vertex_lmis
from mrrsim.stability.cases.siso import algorithm2, loop_and_sets, siso_loop
from mrrsim.stability.cases.ts import check_box, t1_case
from mrrsim.stability.weights import Weights

DEGREES = (0, 1, 2, 3, 4, 6, 8)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--grid", type=int, default=40)
    args = parser.parse_args()
    folder = configs_dir() / "stability"
    print(f"{machine()}, cvxpy {cvxpy.__version__}; medians of {args.repeats}\n")
    print(f"{'case':<8} {'certificate':<34} {'LMIs':>5} {'solve (s)':>10}  status")

    case_a = validate(read_yaml(folder / "case_a.yaml"), SisoStabilityCase, "case_a")
    loop, sets = loop_and_sets(case_a)
    for label, build in (("(3.85)-(3.87)", thesis_lmis), ("vertex LMIs of the loop", vertex_lmis)):
        lmis = build(loop, Weights(case_a.m, case_a.n, 0.2, 0.2))
        wall = median_time(lambda: solve(lmis, loop.order), args.repeats)
        print(f"{'a':<8} {label:<34} {len(lmis):>5} {wall:>10.3f}  {solve(lmis, loop.order).status}")

    for name, schema in (("b", PendulumCase), ("c", TsCase), ("d", TsCase)):
        case = validate(read_yaml(folder / f"case_{name}.yaml"), schema, name)
        ts = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
        form = discrete_lmis if getattr(case, "kind", "") == "car" else continuous_lmis
        for label, matrices in (("reduced set H_t", reduced_set), ("vertex set G_ijl", vertex_set)):
            lmis = form(matrices(ts, Weights(m_prime=case.m_prime, n_prime=case.n_prime)))
            wall = median_time(lambda: solve(lmis, ts.order), args.repeats)
            print(f"{name:<8} {label:<34} {len(lmis):>5} {wall:>10.3f}  {solve(lmis, ts.order).status}")

    grid_mp = np.linspace(*case_a.grid.m_prime, args.grid)
    grid_np = np.linspace(*case_a.grid.n_prime, args.grid)
    print(
        f"\nAlgorithm 2, case a, {args.grid} × {args.grid} grid over m′ ∈ {list(case_a.grid.m_prime)}, n′ ∈ {list(case_a.grid.n_prime)}"
    )
    print(f"{'certificate':<34} {'wall (s)':>9} {'feasible':>9}  choice (least Σx²)")
    for name, label in (("thesis", "(3.85)-(3.87)"), ("vertex", "vertex LMIs of the loop")):
        start = time.perf_counter()
        feasible, best = algorithm2(loop, sets, case_a, name, grid_mp, grid_np)
        wall = time.perf_counter() - start
        chosen = "none" if best is None else f"m′ = {best[0]:.3f}, n′ = {best[1]:.3f}"
        print(f"{label:<34} {wall:>9.1f} {int(feasible.sum()):>5}/{feasible.size}  {chosen}")

    families(folder, case_a)
    benchmark()


def families(folder, case_a: SisoStabilityCase) -> None:
    """Section 3: every family's levels on every case, timed."""
    loop, sets = loop_and_sets(case_a)
    point, box = case_a.tuning[0], tuple(case_a.state_box)
    loops = {"a": (siso_loop(loop, sets, Weights(case_a.m, case_a.n, point.m_prime, point.n_prime), box), [box, box])}
    for name, module, schema in (("b", pendulum_case, PendulumCase), ("c", car_case, TsCase), ("d", chua_case, TsCase)):
        case = validate(read_yaml(folder / f"case_{name}.yaml"), schema, name)
        for label, weighted in (
            (name, module.weighted_loop(case)),
            (f"{name} T1", module.weighted_loop(t1_case(case))),
        ):
            loops[label] = (weighted, check_box(module.STATE_BOX, weighted))
    # every level up to the cap: case b with its first gain reversed, which nothing can certify
    case_b = validate(read_yaml(folder / "case_b.yaml"), PendulumCase, "b")
    reversed_b = pendulum_case.weighted_loop(case_b.model_copy(update={"F": [[-v for v in case_b.F[0]], case_b.F[1]]}))
    loops["b, −f¹"] = (reversed_b, loops["b"][1])
    # no global certificate, a regional one: case b with its second gain at 0.3
    weak_b = pendulum_case.weighted_loop(case_b.model_copy(update={"F": [case_b.F[0], [0.3 * v for v in case_b.F[1]]]}))
    loops["b, 0.3f²"] = (weak_b, loops["b"][1])
    print("\nCertificate families, every level tried (built + solved; the 10⁵-state check apart)")
    print(f"{'case':<8} {'family':<10} {'level':<46} {'LMIs':>5} {'solve (s)':>10} {'check (s)':>10}  status")
    for name, (weighted, box) in loops.items():
        states = np.random.default_rng(0).uniform(*np.array(box, dtype=float).T, size=(100_000, len(box)))
        for family in CERTIFICATES:
            result = run_family(weighted, family, states)
            for attempt in result.attempts:
                start = time.perf_counter()
                if attempt.certificate.feasible:
                    weighted.sampled_check(attempt.certificate.P, states)
                check_s = time.perf_counter() - start if attempt.certificate.feasible else 0.0
                print(
                    f"{name:<8} {family:<10} {attempt.level.text(weighted):<46} {attempt.lmis:>5} "
                    f"{attempt.solve_s:>10.2f} {check_s:>10.2f}  {attempt.status}"
                    + ("" if attempt.region is None else f" in xᵀPx ≤ {attempt.region:.4g}")
                )
            if result.capped:
                print(f"{name:<8} {family:<10} stopped at the {TIME_CAP_S:g} s cap")


def _brute_force(a: float, b: float) -> bool:
    return gridded_common_P(tanaka_wang(a, b))


def _polya(a: float, b: float, degree: int) -> bool:
    loop = tanaka_wang(a, b)
    return solve(polya_lmis(loop, whole_simplex(loop), degree), 2).feasible


def _boundary(test, lo: float = 1.0, hi: float = 6.0, steps: int = 14) -> float:
    """The largest b in [lo, hi] where ``test(b)`` holds, by bisection (feasible at lo, not at hi)."""
    for _ in range(steps):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if test(mid) else (lo, mid)
    return lo


def benchmark() -> None:
    """Section 4: the Tanaka & Wang boundary per degree, and its region over an (a, b) grid."""
    print("\nTanaka & Wang two-rule benchmark, gains placing −2, −2; boundary b* at a = 2 (bisection, 14 steps)")
    print(f"{'condition':<28} {'b*':>8} {'wall (s)':>9}")
    for degree in DEGREES:
        start = time.perf_counter()
        b = _boundary(lambda b: _polya(2.0, b, degree))
        print(f"{'Pólya degree ' + str(degree):<28} {b:>8.3f} {time.perf_counter() - start:>9.2f}")
    start = time.perf_counter()
    b = _boundary(lambda b: _brute_force(2.0, b))
    print(f"{'brute force, 201 weights':<28} {b:>8.3f} {time.perf_counter() - start:>9.2f}")
    a_values, b_values = np.arange(2.0, 14.1, 3.0), np.arange(2.5, 4.76, 0.25)
    print(
        f"\nFeasible (#) over a ∈ {a_values.tolist()} (rows), b ∈ [{b_values[0]}, {b_values[-1]}] step 0.25 (columns)"
    )
    for label, test in [(f"degree {d}", lambda a, b, d=d: _polya(a, b, d)) for d in (0, 1, 4, 8)] + [
        ("brute force", _brute_force)
    ]:
        print(label)
        for a in a_values:
            print(f"  a = {a:>4.1f}  " + "".join("#" if test(a, b) else "." for b in b_values))


if __name__ == "__main__":
    main()

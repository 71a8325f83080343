"""What every Sec. 3.4 case reports about its certificates: the thesis's reduced set H_t, solved,
every registered certificate family (:mod:`mrrsim.stability.families`: the sound vertex set and
the membership-function-aware ones), the thesis's P checked, falsification beside each, and the
certificate's V along the simulated runs."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Callable, NamedTuple

import numpy as np

from mrrsim.stability.families import FamilyResult, certify_loop, family_lines
from mrrsim.stability.lmi import Certificate, Falsification, check, solve
from mrrsim.stability.mimo import (
    TsLoop,
    closed_loop,
    continuous_lmis,
    discrete_lmis,
    falsify,
    reduced_closed_loop,
    reduced_set,
    vertex_set,
)
from mrrsim.stability.polytopic import Firing, PolytopicLoop, ts_loop, unstable
from mrrsim.stability.weights import Weights


@dataclasses.dataclass
class TsCertificates:
    continuous: bool
    weights: Weights
    thesis_P: np.ndarray | None
    reduced: Certificate
    vertex: Certificate
    thesis_P_reduced: Certificate | None
    thesis_P_vertex: Certificate | None
    falsified: dict[str, Falsification]
    H: dict[str, np.ndarray]
    """The reduced set (3.114)."""
    G: dict[str, np.ndarray]
    """The vertex set: every G_ijl (3.110)."""
    pairing_error: float
    """Largest |entry| of (3.117)'s matrix minus (3.108)'s, at the MFs' weights over random states."""
    loop: PolytopicLoop
    """(3.108) with the membership functions' weights: what the families certify."""
    check_box: np.ndarray
    """Where each family's answer was sampled (n, 2)."""
    families: dict[str, FamilyResult]
    t1_loop: PolytopicLoop
    """The same plant under the T1 controller (3.102) on the plant's sets: q = w̲ = w̄, one bank."""
    t1_families: dict[str, FamilyResult]


def mf_loop(
    name: str,
    loop: TsLoop,
    w: Weights,
    firing: Firing,
    half_width: float,
    continuous: bool,
    t1_controller: bool,
) -> PolytopicLoop:
    """(3.108) on premise x₁ with the case's firing strengths, the premise box ±``half_width``
    (beyond which the case's membership functions are constant). A T1 controller on the plant's
    sets (``t1_controller``) makes q, w̲ and w̄ one function of the state: one bank."""
    banks = ("q", "q", "q") if t1_controller else ("q", "lower", "upper")
    box = np.array([[-half_width, half_width]])
    return ts_loop(name, loop, w, firing, box, continuous, banks, constant_outside=True)


def t1_case(case: Any) -> Any:
    """The same case under the T1 controller (3.102): the plant's sets (spread 0), m′ = 1, n′ = 0."""
    return case.model_copy(update={"spread": 0.0, "m_prime": 1.0, "n_prime": 0.0})


class Certified(NamedTuple):
    """What every Takagi-Sugeno case's ``analyse`` opens with: the loop (3.98)-(3.101), the IT2
    controller's weights (m′, n′) and the certificates at the case's state box."""

    loop: TsLoop
    it2: Weights
    certificates: TsCertificates


def certified(case: Any, box: np.ndarray, weighted_loop: Callable[[Any], PolytopicLoop]) -> Certified:
    """The opening of a Takagi-Sugeno case's analysis: its loop and IT2 weights from the case, and
    :func:`certify` at the state ``box`` with the case's membership-function loop
    (``weighted_loop(case)``) and the T1 controller's, the random draws seeded by the case's seed.

    Parameters
    ----------
    case
        A Takagi-Sugeno case (its A, b, F, m′, n′, the thesis's P, seed).
    box
        The state box, one row (low, high) per state.
    weighted_loop
        The case's loop with its membership functions' weights (:func:`mf_loop`).
    """
    loop = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
    thesis_P = None if case.thesis_P is None else np.array(case.thesis_P)
    it2 = Weights(m_prime=case.m_prime, n_prime=case.n_prime)
    rng = np.random.default_rng(case.seed)
    certificates = certify(loop, it2, thesis_P, box, rng, weighted_loop(case), weighted_loop(t1_case(case)))
    return Certified(loop, it2, certificates)


def check_box(box: np.ndarray, loop: PolytopicLoop) -> np.ndarray:
    """The case's state ``box``, on the premise coordinates widened to cover the premise box
    grown 1.5 times about its centre: the check also samples where the weights are constant."""
    out = np.array(box, dtype=float)
    for axis, (lo, hi) in zip(loop.premise, loop.premise_box):
        centre, half = (lo + hi) / 2, 0.75 * (hi - lo)
        out[axis] = [min(out[axis, 0], centre - half), max(out[axis, 1], centre + half)]
    return out


def certify(
    loop: TsLoop,
    w: Weights,
    thesis_P: np.ndarray | None,
    box: np.ndarray,
    rng: np.random.Generator,
    weighted: PolytopicLoop,
    t1: PolytopicLoop,
) -> TsCertificates:
    """``weighted``: (3.108) with the case's membership functions (:func:`mf_loop`); ``t1`` the
    same under the T1 controller, whose families are run too."""
    continuous = weighted.continuous
    lmis = continuous_lmis if continuous else discrete_lmis

    def own_weights(x: np.ndarray) -> list[np.ndarray]:
        return [h[0] for h in weighted.factor_weights(x[None])]

    H, G = reduced_set(loop, w), vertex_set(loop, w)
    pairing_error = 0.0
    for x in rng.uniform(box[:, 0], box[:, 1], size=(500, len(box))):
        weights = own_weights(x)
        exact = closed_loop(loop, w, *weights)
        pairing_error = max(pairing_error, float(np.abs(reduced_closed_loop(loop, w, *weights) - exact).max()))
    reduced_lmis, vertex_lmis = lmis(H), lmis(G)
    reduced = solve(reduced_lmis, loop.order)
    sampled_box = check_box(box, weighted)
    families, t1_families = certify_loop(weighted, sampled_box, rng), certify_loop(t1, sampled_box, rng)
    vertex = families["vertex"].final.certificate
    falsified = {}
    for label, P in (
        ("reduced-set P", reduced.P if reduced.feasible else None),
        ("vertex P", vertex.P if vertex.feasible else None),
        ("thesis P", thesis_P),
    ):
        if P is None:
            continue
        falsified[f"{label}, random weights"] = falsify(loop, P, w, box, rng, continuous)
        falsified[f"{label}, the MFs' weights"] = falsify(loop, P, w, box, rng, continuous, own_weights)
    return TsCertificates(
        continuous,
        w,
        thesis_P,
        reduced,
        vertex,
        None if thesis_P is None else check(reduced_lmis, thesis_P),
        None if thesis_P is None else check(vertex_lmis, thesis_P),
        falsified,
        H,
        G,
        pairing_error,
        weighted,
        sampled_box,
        families,
        t1,
        t1_families,
    )


def matrix_text(P: np.ndarray | None, digits: int = 4) -> str:
    return "–" if P is None else "[" + "; ".join(" ".join(f"{v:.{digits}f}" for v in row) for row in P) + "]"


def certificate_lines(c: TsCertificates) -> list[str]:
    """The certificates' table, the thesis's P, and the falsification results, as Markdown."""
    form = "(3.137) HᵀP + PH ≺ 0" if c.continuous else "(3.118) HᵀPH − P ≺ 0"
    ours = c.reduced.P if c.reduced.feasible else None
    if ours is not None and c.thesis_P is not None:
        ours = ours * c.thesis_P[0, 0] / ours[0, 0]

    def verdict(x: Certificate | None) -> str:
        return "–" if x is None else f"{x.status} (margin {min(x.margins.values()):.3g}, binding {x.binding})"

    m_p, n_p = c.weights.m_prime, c.weights.n_prime
    lines = [f"m′ = {m_p:g}, n′ = {n_p:g} (the reduced set sees only m′ + n′ = {m_p + n_p:g}); {form}", ""]
    lines += [
        "| certificate | LMIs | feasible | P (scaled to the thesis's P₁₁) | thesis P satisfies them |",
        "|---|---|---|---|---|",
    ]
    lines.append(
        f"| thesis: reduced set H_t (3.114) | {len(c.H)} | {c.reduced.status} | {matrix_text(ours)} | {verdict(c.thesis_P_reduced)} |"
    )
    vertex = c.vertex.P if c.vertex.feasible else None
    if vertex is not None and c.thesis_P is not None:
        vertex = vertex * c.thesis_P[0, 0] / vertex[0, 0]
    lines.append(
        f"| sound: all G_ijl (3.110) | {len(c.vertex.margins) - 1 if c.vertex.margins else '–'} | {c.vertex.status} | "
        f"{matrix_text(vertex)} | {verdict(c.thesis_P_vertex)} |"
    )
    lines += [
        "",
        f"(3.117) against (3.108) at the MFs' own weights over 500 random states: largest entry difference "
        f"{c.pairing_error:.3g} (they agree only where g_ijl = g_ilj and g_ijj = g_jii).",
        "",
        f"Thesis P: {matrix_text(c.thesis_P)}",
        "",
        "Falsification at random states (see the docs of `mimo.falsify`):",
        "",
    ]
    bound = "V̇/V" if c.continuous else "V⁺/V"
    for name, f in c.falsified.items():
        ok = (f"{bound} < 0" if c.continuous else f"{bound} < 1") + " at every sample"
        lines.append(
            f"- {name}: "
            + (ok if f.passed else f"violated at {f.violations}/{f.trajectories} samples")
            + f" (max {bound} {f.worst_ratio:.3g})"
        )
    if not c.vertex.feasible:
        unstable_vertices = [k for k, G in c.G.items() if unstable(G, c.continuous)]
        lines.append(
            "- The vertex condition certifies nothing here"
            + (f" (vertex {', '.join(unstable_vertices)} is itself unstable)" if len(unstable_vertices) == 1 else "")
            + (
                f" (vertices {', '.join(unstable_vertices)} are themselves unstable)"
                if len(unstable_vertices) > 1
                else ""
            )
            + "; that is no proof of instability: see the membership-function-aware families below."
        )
    lines += ["", "The IT2 loop (3.108):", ""] + family_lines(c.families, c.loop, c.check_box)
    lines += ["", "The T1 controller's loop (3.102), on the plant's sets (one bank, so Pólya's degree counts):", ""]
    return lines + family_lines(c.t1_families, c.t1_loop, c.check_box)


#: label -> (states (T, n) of a simulated run, the families of the loop it runs)
Runs = dict[str, tuple[np.ndarray, dict[str, FamilyResult]]]


def certified_P(families: dict[str, FamilyResult]) -> tuple[str, np.ndarray] | None:
    """The first registered family that certifies, and its P; None if none does."""
    return next(((name, r.P) for name, r in families.items() if r.certified), None)


def lyapunov_values(runs: Runs) -> dict[str, tuple[str, np.ndarray] | None]:
    """Per run, the first certifying family of its loop and V = xᵀPx along the run (None if none certifies)."""
    out = {}
    for label, (x, families) in runs.items():
        found = certified_P(families)
        out[label] = None if found is None else (found[0], np.einsum("ti,ij,tj->t", x, found[1], x))
    return out


def lyapunov_lines(runs: Runs) -> list[str]:
    """V = xᵀPx of each run's first certifying family along it."""
    lines = ["", "V = xᵀPx along the simulated runs, P of the first family that certifies the run's loop:", ""]
    for label, found in lyapunov_values(runs).items():
        if found is None:
            lines.append(f"- {label}: no family certifies its loop, so there is no V to follow")
            continue
        name, V = found
        rises = int((np.diff(V) > 1e-12 * V[0]).sum())
        lines.append(
            f"- {label} ({name}): V(end)/V(0) = {V[-1] / V[0]:.3g}; V rose on {rises} of {len(V) - 1} steps"
            + (f" (largest rise ratio {float(np.max(V[1:] / V[:-1])):.4g})" if rises else "")
        )
    return lines


def lyapunov_figure(path: Path, t: np.ndarray, runs: Runs, title: str, time_label: str = "t (s)") -> list[Path]:
    """V(x(t)) / V(x(0)) along the runs whose loops are certified, on a log axis; none if none is."""
    from mrrsim.plots import series_figure

    ratios = {
        f"{label} ({name})": np.maximum(V / V[0], 1e-16)
        for label, found in lyapunov_values(runs).items()
        if found is not None
        for name, V in [found]
    }
    if not ratios:
        return []
    return [series_figure(path, t, ratios, f"{title}: V = xᵀPx", "V(t) / V(0)", time_label, log=True)]

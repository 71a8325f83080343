"""What every Sec. 3.4 case reports about its certificates: the thesis's reduced set H_t and the
sound vertex set, solved, the thesis's P checked against both, and falsification beside each."""

from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np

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


def certify(
    loop: TsLoop,
    w: Weights,
    thesis_P: np.ndarray | None,
    continuous: bool,
    box: np.ndarray,
    rng: np.random.Generator,
    own_weights: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]],
) -> TsCertificates:
    lmis = continuous_lmis if continuous else discrete_lmis
    H, G = reduced_set(loop, w), vertex_set(loop, w)
    pairing_error = 0.0
    for x in rng.uniform(box[:, 0], box[:, 1], size=(500, len(box))):
        weights = own_weights(x)
        exact = closed_loop(loop, w, *weights)
        pairing_error = max(pairing_error, float(np.abs(reduced_closed_loop(loop, w, *weights) - exact).max()))
    reduced_lmis, vertex_lmis = lmis(H), lmis(G)
    reduced, vertex = solve(reduced_lmis, loop.order), solve(vertex_lmis, loop.order)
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
        unstable = [k for k, G in c.G.items() if _unstable(G, c.continuous)]
        lines.append(
            "- The sound condition certifies nothing here"
            + (f" (vertex {', '.join(unstable)} is itself unstable)" if len(unstable) == 1 else "")
            + (f" (vertices {', '.join(unstable)} are themselves unstable)" if len(unstable) > 1 else "")
            + "; that is no proof of instability: see the simulated responses."
        )
    return lines


def _unstable(G: np.ndarray, continuous: bool) -> bool:
    eig = np.linalg.eigvals(G)
    return bool(eig.real.max() >= 0) if continuous else bool(np.abs(eig).max() >= 1)

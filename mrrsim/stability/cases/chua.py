"""Example 2, case study d: Chua's circuit (3.145)–(3.148) under T1 and IT2 TS controllers
switched on at 30 s, and the certificates (3.137) for m′ = n′ = 0.8.

The plant simulated is the circuit itself (``solve_ivp``); the LMIs use the T1 TS model
(3.149). The circuit's values are the ones (3.149) implies, which differ from the printed ones
in two places: A_i's first row (1/C₁)(−1/R − G_i, 1/R, 0) and second row (1/C₂)(1/R, −1/R, 1)
= (0.7143, −0.7143, 0.5) need 1/R = 1.4286 S (the thesis prints R = 1.4286: it is the
conductance; R = 0.7 Ω) and C₂ = 2 (the thesis prints 0.2); C₁ = 0.1, L = 1/7 and Ga = −2 agree.
With the printed values the uncontrolled circuit settles to an equilibrium near 2.6 V instead of
oscillating as Fig. 3.14 shows.

Fig. 3.13's sets M1, M2 on x₁ are not in the text. Chosen: the sector weights of the model,
M1 = clip((G₂ − g(x₁)/x₁)/(G₂ − G₁), 0, 1) (the fuzzy core's SectorWeight) and M2 = 1 − M1, where G₁ = Ga = −2 and G₂ ≈ −0.23
are the resistor slopes A1 and A2 imply (G_i = −C₁(A_i[0, 0] + A_i[0, 1])): an exact sector
model for |x₁| ≤ 6.35. The IT2 sets move M1 by ∓``spread`` (lower, upper, clipped) and M2 takes
the complements.

Transients, measured from the switch-on time t₀ on x₁: rise from 90 % to 10 % of |x₁(t₀)|,
settling into 2 % of |x₁(t₀)|, both in seconds after t₀; overshoot in [t₀, t₀ + 1 s] (the thesis's
"30 s ≤ t ≤ 31 s"), as its footnote 9 defines it, past the starting value towards the other side:
max(0, −sign(x₁(t₀))·x₁(t)) / |x₁(t₀)|, %.
"""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from mrrsim.config.stability import TsCase
from mrrsim.fuzzy import IntervalSet, SectorWeight, tsk5
from mrrsim.stability.mimo import TsLoop
from mrrsim.stability.polytopic import PolytopicLoop
from mrrsim.stability.cases.ts import (
    Runs,
    TsCertificates,
    certificate_lines,
    certified,
    lyapunov_figure,
    lyapunov_lines,
    mf_loop,
)
from mrrsim.stability.weights import Weights

R, R0, C1, C2, L, GA, GB, E = 0.7, 0.0, 0.1, 2.0, 1 / 7, -2.0, 0.1, 1.0
SECTOR_REACH = 8.0
"""|x₁| (V) beyond which the sector weights are clipped, hence constant (they clip near 6.35)."""
STATE_BOX = np.array([[-3.0, 3.0], [-1.0, 1.0], [-4.0, 4.0]])
"""x₁, x₂ (V), x₃ (A): where the falsification samples and, widened on x₁, the certificates are checked."""


def resistor(v: float) -> float:
    """g(v_c1) of (3.148)."""
    if v >= E:
        return GB * v + (GA - GB) * E
    if v <= -E:
        return GB * v - (GA - GB) * E
    return GA * v


def circuit(x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """(3.145)–(3.147)."""
    v1, v2, i = x
    return np.array(
        [
            (1 / C1) * ((v2 - v1) / R - resistor(v1)) + u[0],
            (1 / C2) * ((v1 - v2) / R + i) + u[1],
            (1 / L) * (-v2 - R0 * i) + u[2],
        ]
    )


def sector_slopes(A: np.ndarray) -> tuple[float, float]:
    """G₁, G₂ from A_i's first row (1/C₁)(−1/R − G_i, 1/R, 0)."""
    return tuple(float(-C1 * (row[0] + row[1])) for row in A[:, 0])


@functools.lru_cache(maxsize=8)
def sector_sets(slopes: tuple[float, float], spread: float) -> IntervalSet:
    """M1 and M2 as one bank of two IT2 sets of the fuzzy core: the resistor's sector weights (module
    docstring), M1 moved by ∓``spread`` for its lower and upper functions, M2 their complements."""
    low, high = slopes

    def weights(shift: list[float]) -> SectorWeight:
        return SectorWeight(GA, GB, E, low, high, np.array(shift), np.array([0.0, 1.0]))

    return IntervalSet(weights([-spread, spread]), weights([spread, -spread]))


def memberships(x1: float, slopes: tuple[float, float], spread: float) -> tuple[np.ndarray, np.ndarray]:
    """([M̲1, M̲2], [M̄1, M̄2]) at x₁ (:func:`sector_sets`)."""
    lower, upper = sector_sets(tuple(slopes), spread).interval(x1)
    return np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)


@dataclasses.dataclass
class ChuaRun:
    t: np.ndarray
    x: np.ndarray
    rise: float | None
    settling: float | None
    overshoot: float
    """%, of |x₁(t₀)|, in the first second after the switch-on."""


def run(loop: TsLoop, case: TsCase, w: Weights, spread: float) -> ChuaRun:
    slopes = sector_slopes(loop.A)

    def rhs(t, x):
        if t < case.control_on:
            return circuit(x, np.zeros(3))
        lower, upper = memberships(x[0], slopes, spread)
        return circuit(x, tsk5(lower, upper, np.einsum("jpn,n->pj", loop.F, x), w.m_prime, w.n_prime))

    t = np.arange(0.0, case.duration, 0.001)
    solution = solve_ivp(rhs, (0.0, case.duration), case.initial, t_eval=t, rtol=1e-9, atol=1e-11, max_step=0.005)
    x = solution.y.T
    after = t >= case.control_on
    return ChuaRun(t, x, *transients(t[after], x[after, 0]))


def transients(t: np.ndarray, x1: np.ndarray) -> tuple[float | None, float | None, float]:
    """Rise and settling times (s after t[0]; None where x₁ never gets there) and the overshoot in
    the first second (%) of a regulation of x₁ to 0 from x₁(t[0]), as the module docstring defines them."""
    t0, size = t[0], abs(x1[0])
    below90, below10 = np.flatnonzero(np.abs(x1) <= 0.9 * size), np.flatnonzero(np.abs(x1) <= 0.1 * size)
    rise = float(t[below10[0]] - t[below90[0]]) if below10.size and below90.size else None
    outside = np.flatnonzero(np.abs(x1) > 0.02 * size)
    settling = float(t[outside[-1] + 1] - t0) if outside.size and outside[-1] < len(x1) - 1 else None
    first_second = x1[t <= t0 + 1.0]
    overshoot = 100 * max(0.0, float(np.max(-np.sign(x1[0]) * first_second))) / size
    return rise, settling, overshoot


@dataclasses.dataclass
class ChuaReport:
    case: TsCase
    certificates: TsCertificates
    runs: dict[str, ChuaRun]

    def markdown(self) -> str:
        """The certificates and the transients after the switch-on beside the thesis's, as markdown."""
        case = self.case
        lines = [f"## {case.title or case.name}", ""] + certificate_lines(self.certificates)
        lines += lyapunov_lines(self.lyapunov_runs())
        lines += ["", f"Transients of x₁ after the switch-on at t = {case.control_on:g} s (s):", ""]
        lines += [
            "| controller | ours t_r | ours t_s | ours overshoot in the first second (%) | thesis t_r | thesis t_s |",
            "|---|---|---|---|---|---|",
        ]
        for name, r in self.runs.items():
            thesis = case.thesis_transients.get(name)
            fmt = lambda v: "–" if v is None else f"{v:.2f}"  # noqa: E731
            lines.append(
                f"| {name} | {fmt(r.rise)} | {fmt(r.settling)} | {r.overshoot:.1f} | {fmt(thesis and thesis[0])} | "
                f"{fmt(thesis and thesis[1])} |"
            )
        lines.append(
            'The thesis: the IT2 controller "produces much less overshoot" than T1 in 30 s ≤ t ≤ 31 s (not quantified).'
        )
        return "\n".join(lines)

    def lyapunov_runs(self) -> Runs:
        """Both controllers' runs from the switch-on, states (T, 3), each with its loop's families."""
        c = self.certificates
        return {
            name: (self.runs[name].x[self.runs[name].t >= self.case.control_on], families)
            for name, families in (("IT2", c.families), ("T1", c.t1_families))
        }

    def plot(self, directory: Path) -> list[Path]:
        """Figs. 3.14–3.15: x₁(t) under both controllers, whole run and after the switch-on, and
        the certificates' V along both runs from the switch-on."""
        from mrrsim.plots import series_figure

        case, runs = self.case, self.runs
        t = next(iter(runs.values())).t
        title = case.title or case.name
        zoom = (t >= case.control_on) & (t <= case.control_on + 2.0)
        after = t[t >= case.control_on] - case.control_on
        V = lyapunov_figure(directory / f"{case.name}_V.png", after, self.lyapunov_runs(), title, "t − t₀ (s)")
        return V + [
            series_figure(
                directory / f"{case.name}_x1.png", t, {n: r.x[:, 0] for n, r in runs.items()}, title, "x₁ = v_c1 (V)"
            ),
            series_figure(
                directory / f"{case.name}_x1_after.png",
                t[zoom],
                {n: r.x[zoom, 0] for n, r in runs.items()},
                f"{title}: after the switch-on",
                "x₁ = v_c1 (V)",
            ),
        ]


def weighted_loop(case: TsCase) -> PolytopicLoop:
    """(3.108) with the sector sets M1, M2 on x₁ (constant beyond ±:data:`SECTOR_REACH`): what
    the certificate families certify. Of ``t1_case(case)``: the T1 controller's loop."""
    loop = TsLoop(np.array(case.A), np.array(case.b), np.array(case.F))
    slopes = sector_slopes(loop.A)

    def firing(z: np.ndarray) -> list[np.ndarray]:
        x1 = z[:, :1]  # a column: the sets' shifts broadcast along the rules
        return [memberships(x1, slopes, 0.0)[0], *memberships(x1, slopes, case.spread)]

    w = Weights(m_prime=case.m_prime, n_prime=case.n_prime)
    return mf_loop(case.name, loop, w, firing, SECTOR_REACH, True, case.spread == 0)


def analyse(case: TsCase) -> ChuaReport:
    loop, it2, certificates = certified(case, STATE_BOX, weighted_loop)
    runs = {"T1": run(loop, case, Weights(), 0.0), "IT2": run(loop, case, it2, case.spread)}
    return ChuaReport(case, certificates, runs)

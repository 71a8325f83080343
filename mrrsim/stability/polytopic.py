"""A loop whose matrix is a combination of vertex matrices over a product of simplices,
C(x) = Σ_v h_{1,v₁}(x)·…·h_{F,v_F}(x) C_v, with the weights h_f(x) its membership functions give:
the object every certificate family of :mod:`mrrsim.stability.families` works on.

- The TS loop of Sec. 3.4: factors q, w̲, w̄ (3.109), vertices G_ijl (3.110), C of (3.108)
  (:func:`ts_loop`).
- The SISO A2-C0 loop of Sec. 3.3: factors f̲, f̄, v̲, v̄, vertices C_ijlq
  (:func:`mrrsim.stability.siso.vertex_matrices`, :func:`mrrsim.stability.cases.siso.siso_loop`).

Each factor is a normalised weight vector (≥ 0, summing to 1) that depends on the state only
through its premise coordinates. Factors that are the same function of the state (a T1
controller's w̲ = w̄, or the plant's q where it shares the controller's sets) carry the same
``bank``: a relaxation may treat them as one simplex variable (:mod:`mrrsim.stability.polya`).
"""

from __future__ import annotations

import dataclasses
import itertools
from typing import Callable, Sequence

import numpy as np

from mrrsim.fuzzy import normalised_firing
from mrrsim.stability.lmi import Falsification, Lmi
from mrrsim.stability.mimo import TsLoop, continuous_lmis, decrease_ratios, discrete_lmis
from mrrsim.stability.weights import Weights

#: premise values (N, p) -> every factor's normalised weights, each (N, r_f)
WeightFunction = Callable[[np.ndarray], Sequence[np.ndarray]]
#: premise values (N, p) -> the factors' firing strengths, not yet normalised, each (N, r_f)
Firing = Callable[[np.ndarray], Sequence[np.ndarray]]


@dataclasses.dataclass(frozen=True)
class Factor:
    name: str
    bank: str
    """Factors with the same bank are the same function of the state."""


@dataclasses.dataclass(frozen=True)
class PolytopicLoop:
    """C(x) = Σ_v Π_f h_{f,v_f}(x) C_v: ``vertices`` (r₁, …, r_F, n, n), one ``factors`` entry per
    simplex, ``weights`` of the premise coordinates ``premise`` of x.

    ``premise_box`` ((p, 2)) is where the weights vary. ``constant_outside``: beyond it every
    weight equals its value at the nearest point of the box (membership functions that saturate,
    as cases b–d's do); otherwise nothing is assumed there but that the weights lie in their
    simplices."""

    name: str
    vertices: np.ndarray
    factors: tuple[Factor, ...]
    weights: WeightFunction
    premise: tuple[int, ...]
    premise_box: np.ndarray
    continuous: bool
    constant_outside: bool = False
    prefix: str = "G"

    def __post_init__(self) -> None:
        vertices = np.asarray(self.vertices, dtype=float)
        box = np.atleast_2d(np.asarray(self.premise_box, dtype=float))
        F = len(self.factors)
        if vertices.ndim != F + 2 or vertices.shape[-1] != vertices.shape[-2]:
            raise ValueError(f"vertices must be (r_1, …, r_{F}, n, n) for {F} factors, got shape {vertices.shape}")
        if box.shape != (len(self.premise), 2) or not (box[:, 0] < box[:, 1]).all():
            raise ValueError(
                f"premise_box must hold [low, high] with low < high for each of {len(self.premise)} premises"
            )
        for bank in {f.bank for f in self.factors}:
            sizes = {vertices.shape[k] for k, f in enumerate(self.factors) if f.bank == bank}
            if len(sizes) > 1:
                raise ValueError(f"the factors of bank {bank!r} have different numbers of rules: {sorted(sizes)}")
        object.__setattr__(self, "vertices", vertices)
        object.__setattr__(self, "premise_box", box)

    @property
    def order(self) -> int:
        return self.vertices.shape[-1]

    @property
    def rules(self) -> tuple[int, ...]:
        return self.vertices.shape[:-2]

    def vertex_name(self, v: Sequence[int]) -> str:
        return self.prefix + "".join(str(k + 1) for k in v)

    def factor_weights(self, x: np.ndarray) -> list[np.ndarray]:
        """Every factor's normalised weights at the states ``x`` (N, n), each (N, r_f)."""
        return [np.asarray(h, dtype=float) for h in self.weights(np.asarray(x)[:, list(self.premise)])]

    def closed_loop(self, x: np.ndarray) -> np.ndarray:
        """C(x) at the states ``x`` (N, n): (N, n, n)."""
        return combine(self.vertices, self.factor_weights(x))

    def lmis(self, matrices: dict[str, np.ndarray]) -> list[Lmi]:
        """V = xᵀPx decreases under each matrix: (3.137) continuous, (3.118) discrete (Schur form)."""
        return (continuous_lmis if self.continuous else discrete_lmis)(matrices)

    def decrease(self, P: np.ndarray, x: np.ndarray) -> np.ndarray:
        """V̇/V (continuous, < 0 where V falls) or V(x⁺)/V(x) (discrete, < 1) at the states x (N, n)."""
        return decrease_ratios(self.closed_loop(x), P, x, self.continuous)

    def sampled_check(self, P: np.ndarray, x: np.ndarray) -> Falsification:
        """Whether V falls at every one of the states x (N, n), with the real weights there."""
        ratios = self.decrease(P, x)
        bound = 0.0 if self.continuous else 1.0
        return Falsification(len(x), 1, int((ratios >= bound).sum()), float(ratios.max()))


def combine(vertices: np.ndarray, weights: Sequence[np.ndarray]) -> np.ndarray:
    """Σ_v Π_f weights_f[..., v_f] vertices[v]: weights (N, r_f) each -> (N, n, n)."""
    first, *rest = weights
    out = np.einsum("nr,r...->n...", first, vertices)
    for h in rest:  # contract the next rule axis with each factor in turn
        out = np.einsum("nr,nr...->n...", h, out)
    return out


def vertex_matrices(loop: PolytopicLoop) -> dict[str, np.ndarray]:
    """Every vertex C_v by name: what a condition that ignores the membership functions must cover."""
    return {loop.vertex_name(v): loop.vertices[v] for v in itertools.product(*(range(r) for r in loop.rules))}


def corner_vertices(loop: PolytopicLoop) -> list[tuple[int, ...]]:
    """The vertices that are points of the whole weight set: every factor on one rule, the
    factors of a bank on the same one (G211 is a corner of three distinct simplices, but not of
    one shared: h₂h₁h₁ never comes without h₁h₂h₁)."""
    banks = [f.bank for f in loop.factors]
    return [
        v
        for v in itertools.product(*(range(r) for r in loop.rules))
        if all(v[a] == v[b] for a, b in itertools.combinations(range(len(v)), 2) if banks[a] == banks[b])
    ]


def unstable(C: np.ndarray, continuous: bool) -> bool:
    """Whether ẋ = Cx (an eigenvalue with real part ≥ 0) or x⁺ = Cx (one of modulus ≥ 1) fails to be stable."""
    eig = np.linalg.eigvals(C)
    return bool(eig.real.max() >= 0) if continuous else bool(np.abs(eig).max() >= 1)


def ts_loop(
    name: str,
    loop: TsLoop,
    w: Weights,
    firing: Firing,
    premise_box: np.ndarray,
    continuous: bool,
    banks: tuple[str, str, str],
    constant_outside: bool,
    premise: tuple[int, ...] = (0,),
) -> PolytopicLoop:
    """Sec. 3.4's loop (3.108): factors q, w̲, w̄, the firing strengths ``firing(premise)`` (N, r)
    each normalised (3.109), with ``banks`` naming which are the same function."""
    factors = tuple(Factor(label, bank) for label, bank in zip(("plant q", "controller w̲", "controller w̄"), banks))

    def weights(z: np.ndarray) -> list[np.ndarray]:
        return [normalised_firing(f, factor.name) for f, factor in zip(firing(z), factors)]

    return PolytopicLoop(name, loop.G(w), factors, weights, premise, premise_box, continuous, constant_outside)

"""The SISO A2-C0 loop of Sec. 3.3 simulated from its rules, and the falsification check of a
certificate P: V(x) = xᵀPx must fall along every trajectory.

Rule antecedents are IT2 sets, one per delayed state x(k−j+1), combined by the product t-norm
(3.56)–(3.57), (3.63)–(3.64); the plant's output is the m/n engine (3.62) and the controller's
(3.55). Nothing here uses the LMI matrices, so the simulation is an independent check of them.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Callable, Sequence

import numpy as np

from mrrsim.fuzzy import IntervalSet, LinearConsequents, RuleBase
from mrrsim.stability.lmi import Falsification
from mrrsim.stability.siso import SisoLoop, closed_loop
from mrrsim.stability.weights import Weights


def rule_base(rules: Sequence[Sequence[IntervalSet]]) -> RuleBase:
    """The antecedents as a fuzzy-core rule base over the delay-line state: rule i has the set
    ``rules[i][j]`` on x(k−j), product t-norm (3.56)–(3.57); its consequents are unused (zero)."""
    order = len(rules[0])
    terms = [[sets[j] for sets in rules] for j in range(order)]
    antecedents = np.repeat(np.arange(len(rules))[:, None], order, axis=1)
    return RuleBase(terms, antecedents, LinearConsequents(np.zeros((len(rules), order + 1))))


@dataclasses.dataclass(frozen=True)
class SisoSets:
    """Antecedent sets: ``plant[i][j]`` is rule i's set on x(k−j), ``controller[l][j]`` likewise."""

    plant: Sequence[Sequence[IntervalSet]]
    controller: Sequence[Sequence[IntervalSet]]

    @functools.cached_property
    def plant_rules(self) -> RuleBase:
        return rule_base(self.plant)

    @functools.cached_property
    def controller_rules(self) -> RuleBase:
        return rule_base(self.controller)


def simulate(loop: SisoLoop, sets: SisoSets, w: Weights, history: Sequence[float], steps: int) -> np.ndarray:
    """x(1), x(2), …: ``history`` holds the first n samples in time order, then ``steps`` more."""
    order = loop.order
    x = list(map(float, history))
    if len(x) != order:
        raise ValueError(f"need {order} initial samples, got {len(x)}")
    for _ in range(steps):
        state = np.array(x[::-1][:order])  # [x(k), x(k−1), …]
        vl, vu = sets.controller_rules.firing_interval(state)
        fl, fu = sets.plant_rules.firing_interval(state)
        C = closed_loop(loop, w, fl, fu, vl, vu)
        x.append(float(C[0] @ state))
    return np.array(x)


def falsify_weights(
    loop: SisoLoop,
    P: np.ndarray,
    w: Weights,
    box: tuple[float, float],
    rng: np.random.Generator,
    form: Callable[..., np.ndarray] = closed_loop,
    trajectories: int = 200,
    steps: int = 40,
) -> Falsification:
    """Random initial states in ``box`` and firing strengths redrawn at random at every step:
    V must fall at every step of x(k+1) = C x(k), with C given by ``form`` (the loop itself,
    :func:`~mrrsim.stability.siso.closed_loop`, which the vertex certificate covers, or the
    thesis's (3.69), :func:`~mrrsim.stability.siso.thesis_closed_loop`, which its LMIs cover)."""
    M, Q = len(loop.b), len(loop.c)
    violations, worst = 0, 0.0
    for _ in range(trajectories):
        x = rng.uniform(*box, size=loop.order)
        for _ in range(steps):
            weights = [rng.dirichlet(np.ones(k)) for k in (M, M, Q, Q)]
            nxt = form(loop, w, *weights) @ x
            before, after = x @ P @ x, nxt @ P @ nxt
            if before < 1e-300:
                break
            ratio = after / before
            worst = max(worst, ratio)
            violations += ratio >= 1.0
            x = nxt
    return Falsification(trajectories, steps, int(violations), float(worst))


def falsify_rules(
    loop: SisoLoop,
    sets: SisoSets,
    P: np.ndarray,
    w: Weights,
    box: tuple[float, float],
    rng: np.random.Generator,
    trajectories: int = 200,
    steps: int = 40,
) -> Falsification:
    """The loop itself, from random initial histories in ``box``: does V fall along it?"""
    violations, worst = 0, 0.0
    for _ in range(trajectories):
        x = simulate(loop, sets, w, rng.uniform(*box, size=loop.order), steps)
        states = np.lib.stride_tricks.sliding_window_view(x, loop.order)[:, ::-1]
        v = np.einsum("ki,ij,kj->k", states, P, states)
        live = v[:-1] > 1e-300
        ratios = v[1:][live] / v[:-1][live]
        if ratios.size:
            worst = max(worst, float(ratios.max()))
            violations += int((ratios >= 1.0).sum())
    return Falsification(trajectories, steps, violations, worst)

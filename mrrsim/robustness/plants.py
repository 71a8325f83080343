"""The identification plants of Examples 4 and 5 (Sec. 5.5): y(k+1) = Σᵢ aᵢ y(k−i) + Σⱼ fⱼ(uⱼ(k)),
(5.53), (5.55) and (5.57), whose static parts fⱼ are unknown and identified by TSK systems.

The plant is simulated once with the true fⱼ and once per fuzzy model, the model fed the
deviated inputs uⱼ(k)(1 + δ) (Tables 5.13, 5.16, 5.21: "the input u(k) is deviated by 0.01u(k)
…"). The model runs in parallel (its own past outputs, not the plant's), so the error it makes
in fⱼ accumulates through the linear part as it would in an identifier used for control.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.membership import FloatArray


@dataclasses.dataclass(frozen=True)
class Plant:
    """y(k+1) = Σᵢ aᵢ y(k−i) + Σⱼ fⱼ(uⱼ(k)): ``a`` the coefficients of y(k), y(k−1), …"""

    a: tuple[float, ...]
    functions: int
    """How many unknown static functions, each of its own input."""


PLANTS = {
    "0.3 y(k) + 0.6 y(k-1) + f(u(k))": Plant((0.3, 0.6), 1),  # (5.53), Example 4 Part A
    "0.4 y(k) + f(u(k))": Plant((0.4,), 1),  # (5.55), Example 4 Part B
    "0.2 y(k) + f(u1(k)) + g(u2(k))": Plant((0.2,), 2),  # (5.57), Example 5
}


def sinusoid(offset: float, amplitude: float, period: float, steps: int) -> FloatArray:
    """u(k) = offset + amplitude·sin(2πk/period), k = 0 … steps − 1."""
    k = np.arange(steps)
    return offset + amplitude * np.sin(2 * np.pi * k / period)


def respond(plant: Plant, static_terms: Sequence[ArrayLike], y0: float = 0.0) -> FloatArray:
    """y(0 … N) from y(0) = ``y0`` (earlier outputs zero) and each fⱼ(uⱼ(k)) for k = 0 … N − 1;
    the terms may carry leading batch axes (…, N), as may the result (…, N + 1)."""
    if len(static_terms) != plant.functions:
        raise ValueError(f"the plant has {plant.functions} static functions, got {len(static_terms)} terms")
    drive = np.sum(np.broadcast_arrays(*(np.asarray(t, dtype=float) for t in static_terms)), axis=0)
    steps = drive.shape[-1]
    y = np.zeros((*drive.shape[:-1], steps + len(plant.a)))  # len(a) − 1 zero pasts, then y(0)
    first = len(plant.a) - 1
    y[..., first] = y0
    for k in range(steps):
        now = first + k
        y[..., now + 1] = sum(a * y[..., now - i] for i, a in enumerate(plant.a)) + drive[..., k]
    return y[..., first:]

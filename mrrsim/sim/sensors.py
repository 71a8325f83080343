"""The angle sensor: an incremental encoder's quantization plus seeded Gaussian noise."""

from __future__ import annotations

from typing import Callable

import numpy as np
from numpy.typing import NDArray

from mrrsim.sim.kernels import quantised

FloatArray = NDArray[np.float64]


class Encoder:
    """q_meas = res·round(q/res) + N(0, σ²), res = 2π / counts_per_rev (output side, rad).

    ``counts_per_rev`` None means no quantization; ``noise_std`` (rad) 0 means no noise. The
    default resolution used by experiment configs, 409 600 counts per output revolution, is a
    1024-line motor encoder read in quadrature (4096 counts) behind a 100:1 harmonic drive.
    """

    def __init__(self, counts_per_rev: float | None, noise_std: float, rng: np.random.Generator) -> None:
        if counts_per_rev is not None and not counts_per_rev > 0:
            raise ValueError(f"encoder counts per revolution must be > 0, got {counts_per_rev}")
        if not noise_std >= 0:
            raise ValueError(f"angle noise standard deviation must be >= 0, got {noise_std}")
        self.resolution = None if counts_per_rev is None else 2 * np.pi / counts_per_rev
        self.noise_std = float(noise_std)
        self.rng = rng

    @staticmethod
    def for_rows(encoders: list[Encoder]) -> Callable[[FloatArray], FloatArray]:
        """A function measuring row b of q (shape (B, J)) with ``encoders[b]``: one rounding when no
        encoder adds noise and all share a resolution (or there is one), compiled
        (:func:`mrrsim.sim.kernels.quantised`) where nothing adds noise."""
        first = encoders[0]
        if len(encoders) == 1 or all(e.noise_std == 0 and e.resolution == first.resolution for e in encoders):
            if first.noise_std == 0 and first.resolution is not None:
                return lambda q: quantised(q, first.resolution)
            return first
        return lambda q: np.stack([e(row) for e, row in zip(encoders, q)])

    def __call__(self, q: FloatArray) -> FloatArray:
        out = q if self.resolution is None else self.resolution * np.round(q / self.resolution)
        if self.noise_std > 0:
            out = out + self.rng.normal(0.0, self.noise_std, size=np.shape(q))
        return out

"""The angle sensor: an incremental encoder's quantization plus seeded Gaussian noise."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from mrrsim.sim.kernels import measured

FloatArray = NDArray[np.float64]


class Encoder:
    """q_meas = res·round(q/res) + N(0, σ²), res = 2π / counts_per_rev (output side, rad).

    The default resolution of experiment configs, 409 600 counts per output revolution, is a
    1024-line motor encoder read in quadrature (4096 counts) behind a 100:1 harmonic drive.

    Parameters
    ----------
    counts_per_rev
        Counts per output revolution; None: no quantization.
    noise_std
        σ of the angle noise, rad; 0: none.
    rng
        The encoder's own generator: the loop draws its noise ahead of the readings
        (:class:`RowEncoders`), so a generator shared with anything else would change the stream.
    """

    def __init__(self, counts_per_rev: float | None, noise_std: float, rng: np.random.Generator) -> None:
        if counts_per_rev is not None and not counts_per_rev > 0:
            raise ValueError(f"encoder counts per revolution must be > 0, got {counts_per_rev}")
        if not noise_std >= 0:
            raise ValueError(f"angle noise standard deviation must be >= 0, got {noise_std}")
        self.resolution = None if counts_per_rev is None else 2 * np.pi / counts_per_rev
        self.noise_std = float(noise_std)
        self.rng = rng


#: Readings whose noise :class:`RowEncoders` draws at once, per noisy encoder.
NOISE_BLOCK = 1000


class RowEncoders:
    """Encoders read together, row b of q (B, J) by ``encoders[b]``: one compiled call a reading
    (:func:`mrrsim.sim.kernels.measured`), the noise of each noisy encoder drawn from its own
    generator for :data:`NOISE_BLOCK` readings at once, which gives the same numbers in the same
    order as a draw of J per reading."""

    def __init__(self, encoders: list[Encoder]) -> None:
        self.encoders = encoders
        self.resolution = np.array([0.0 if e.resolution is None else e.resolution for e in encoders])
        self.noisy = np.array([e.noise_std > 0 for e in encoders])
        self.any_noisy = bool(self.noisy.any())
        self.noise: FloatArray | None = None
        self.next = 0

    def __call__(self, q: FloatArray) -> FloatArray:
        """The readings (B, J), rad, of the true angles ``q`` (B, J)."""
        if self.noise is None or self.next == len(self.noise):
            self.noise, self.next = self._draw(q.shape), 0
        reading = measured(q, self.resolution, self.noisy, self.noise[self.next])
        self.next += self.any_noisy
        return reading

    def _draw(self, shape: tuple[int, int]) -> FloatArray:
        """The next NOISE_BLOCK readings' noise, (readings, B, J); zeros for an encoder without (one
        reading's worth, drawn nothing, when no encoder has noise)."""
        if not self.any_noisy:
            return np.zeros((1, *shape))
        noise = np.zeros((NOISE_BLOCK, *shape))
        for b in np.flatnonzero(self.noisy):
            encoder = self.encoders[b]
            noise[:, b] = encoder.rng.normal(0.0, encoder.noise_std, size=(NOISE_BLOCK, shape[1]))
        return noise

"""Joint-rate estimates from measured angles, as a controller on the real robot must make them.

The thesis's controllers need ė but its robot measures only angles (encoders over CAN), so
mrrsim's controllers never see the true rate: they see one of these estimates.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


class RateEstimator:
    """Backward difference (q_k − q_{k−1})/T, optionally through a first-order low-pass filter.

    ``cutoff_hz`` None gives the plain difference. Otherwise the difference is filtered by the
    exact discretisation of 1/(τs + 1), τ = 1/(2π·cutoff): y_k = y_{k−1} + α(d_k − y_{k−1}),
    α = 1 − exp(−T/τ). The first tick after :meth:`reset` returns ``initial_rate``. The estimate
    runs in the controller's kernel; this holds its settings and initial state.
    """

    def __init__(self, period: float, cutoff_hz: float | None = None) -> None:
        if not period > 0:
            raise ValueError(f"control period must be > 0, got {period}")
        if cutoff_hz is not None and not cutoff_hz > 0:
            raise ValueError(f"rate filter cutoff must be > 0 Hz, got {cutoff_hz}")
        self.period = period
        self.cutoff_hz = cutoff_hz
        self.alpha = 1.0 if cutoff_hz is None else 1.0 - np.exp(-2 * np.pi * cutoff_hz * period)
        self.previous: FloatArray | None = None
        self.rate: FloatArray | None = None

    def reset(self, q: FloatArray, initial_rate: FloatArray | None = None) -> None:
        """Start from measured angles ``q`` (shape (B, J)) and an assumed rate (default 0): the state
        the controller's kernel (:func:`mrrsim.control.kernels.track`) then carries on from."""
        self.previous = np.array(q, dtype=float)
        self.rate = np.zeros_like(self.previous) if initial_rate is None else np.array(initial_rate, dtype=float)

"""The metrics of Sec. 4.4.2 accumulated block by block as a run streams, so that a run's memory
does not grow with its duration: over the evaluation window (the same numbers as
:func:`~mrrsim.analysis.metrics.metrics` of the full trace) and per fixed interval, for drift
curves, with the adapted parameters' drift max |Θ − Θ₀| beside them."""

from __future__ import annotations

import dataclasses
import numpy as np
from numpy.typing import NDArray

from mrrsim.analysis.metrics import Metrics, Window, at_limit
from mrrsim.sim import Trace

FloatArray = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class IntervalMetrics:
    """Per interval [start, start + length) s and joint: MSE (deg²), max |e| (deg), RMS and peak
    τ (N·m), and max over the interval and the joint's parameters of |Θ − Θ₀| (None: nothing adapts)."""

    length: float
    start: FloatArray
    mse_deg2: FloatArray
    max_abs_error_deg: FloatArray
    rms_torque: FloatArray
    peak_torque: FloatArray
    theta_drift: FloatArray | None
    samples: NDArray[np.int64]

    def as_dict(self) -> dict:
        out = {
            "length_s": self.length,
            "start_s": self.start.tolist(),
            "mse_deg2": self.mse_deg2.tolist(),
            "max_abs_error_deg": self.max_abs_error_deg.tolist(),
            "rms_torque_nm": self.rms_torque.tolist(),
            "peak_torque_nm": self.peak_torque.tolist(),
            "samples": self.samples.tolist(),
        }
        if self.theta_drift is not None:
            out["max_theta_drift"] = self.theta_drift.tolist()
        return out


class _Sums:
    """Σe², max |e|, Στ², max |τ| and the count, per joint, for a growing set of bins."""

    def __init__(self, n_joints: int, drift: bool) -> None:
        self.n_joints, self.drift = n_joints, drift
        self.e2 = np.zeros((0, n_joints))
        self.e_max = np.zeros((0, n_joints))
        self.tau2 = np.zeros((0, n_joints))
        self.tau_max = np.zeros((0, n_joints))
        self.theta_max = np.zeros((0, n_joints))
        self.count = np.zeros(0, dtype=np.int64)

    def add(self, bins: NDArray[np.intp], e: FloatArray, tau: FloatArray, drift: FloatArray | None) -> None:
        if not len(bins):
            return
        grow = int(bins.max()) + 1 - len(self.count)
        if grow > 0:
            for name in ("e2", "e_max", "tau2", "tau_max", "theta_max"):
                setattr(self, name, np.concatenate([getattr(self, name), np.zeros((grow, self.n_joints))]))
            self.count = np.concatenate([self.count, np.zeros(grow, dtype=np.int64)])
        if bins[0] == bins[-1]:  # the common case, a block inside one bin: plain reductions
            b = bins[0]
            self.e2[b] += (e**2).sum(axis=0)
            self.e_max[b] = np.maximum(self.e_max[b], np.abs(e).max(axis=0))
            self.tau2[b] += (tau**2).sum(axis=0)
            self.tau_max[b] = np.maximum(self.tau_max[b], np.abs(tau).max(axis=0))
            if drift is not None:
                self.theta_max[b] = np.maximum(self.theta_max[b], drift.max(axis=0))
            self.count[b] += len(bins)
            return
        np.add.at(self.e2, bins, e**2)
        np.maximum.at(self.e_max, bins, np.abs(e))
        np.add.at(self.tau2, bins, tau**2)
        np.maximum.at(self.tau_max, bins, np.abs(tau))
        if drift is not None:
            np.maximum.at(self.theta_max, bins, drift)
        np.add.at(self.count, bins, 1)


class StreamingMetrics:
    """One run's metrics, fed its blocks of ticks as :func:`~mrrsim.sim.simulate` hands them on.

    ``interval`` (s) cuts time into [0, I), [I, 2I), …; ``theta0`` is Θ₀, of shape (2M,) or
    (J, 2M), when the run's controller reports ``theta`` (else None); ``torque_limit`` (J,), N·m,
    the joints' limits, for the window's saturation share (None: not counted).
    """

    def __init__(
        self,
        n_joints: int,
        window: Window,
        interval: float,
        theta0: FloatArray | None = None,
        torque_limit: FloatArray | None = None,
    ) -> None:
        if not interval > 0:
            raise ValueError(f"interval must be > 0 s, got {interval}")
        self.window, self.interval, self.theta0, self.torque_limit = window, interval, theta0, torque_limit
        self._window = _Sums(n_joints, False)
        self._intervals = _Sums(n_joints, theta0 is not None)
        self._at_limit = np.zeros(n_joints, dtype=np.int64)

    def add(self, trace: Trace) -> None:
        """The run's next ticks."""
        if not len(trace):
            return
        e, tau = np.degrees(trace.e), trace.tau
        theta0 = self.theta0
        # Θ beside a law with more rules is NaN-padded in the record: this controller's 2M entries lead
        drift = None if theta0 is None else np.abs(trace.controller["theta"][..., : theta0.shape[-1]] - theta0).max(axis=-1)
        inside = np.flatnonzero(self.window.mask(trace.t))
        self._window.add(np.zeros(len(inside), dtype=np.intp), e[inside], tau[inside], None)
        if self.torque_limit is not None:
            self._at_limit += at_limit(tau[inside], self.torque_limit).sum(axis=0)
        self._intervals.add(np.floor(trace.t / self.interval + 1e-9).astype(np.intp), e, tau, drift)

    def metrics(self) -> Metrics:
        """The window's metrics; ValueError if no tick fell inside the window."""
        s = self._window
        if not s.count.size:
            ticks = int(self._intervals.count.sum())
            raise ValueError(f"no samples in the evaluation window {self.window.describe()} (run length {ticks} ticks)")
        n = int(s.count[0])
        saturation = None if self.torque_limit is None else self._at_limit / n
        return Metrics(s.e2[0] / n, s.e_max[0], np.sqrt(s.tau2[0] / n), s.tau_max[0], n, saturation)

    def intervals(self) -> IntervalMetrics:
        s = self._intervals
        n = np.maximum(s.count, 1)[:, None]
        return IntervalMetrics(
            self.interval,
            np.arange(len(s.count)) * self.interval,
            s.e2 / n,
            s.e_max,
            np.sqrt(s.tau2 / n),
            s.tau_max,
            s.theta_max if s.drift else None,
            s.count,
        )

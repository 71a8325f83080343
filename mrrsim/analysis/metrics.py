"""Tracking metrics of Sec. 4.4.2: MSE (4.52) in deg², PIm, torque effort, peak error; and the
share of ticks each joint spent at its torque limit (not the thesis's: a comparison of saturated
controllers compares their limits, so a run past :data:`SATURATED` is marked)."""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from mrrsim.sim import Trace

FloatArray = NDArray[np.float64]

#: The share of the window's ticks at the torque limit above which a run is marked saturated
#: (the table's †, the console's warning).
SATURATED = 0.01


def at_limit(tau: FloatArray, torque_limit: FloatArray) -> NDArray[np.bool_]:
    """Which applied torques (T, J), N·m, sit at their joint's limit (J,), N·m (|τ| within 1e-9
    relative of it: the actuator clips to the limit exactly)."""
    return np.abs(tau) >= np.asarray(torque_limit) * (1.0 - 1e-9)


@dataclasses.dataclass(frozen=True)
class Window:
    """The evaluation window [start, end) in seconds of simulated time; ``end`` None: to the end.

    Parameters
    ----------
    start
        The window's start, s.
    end
        Its end, s; None: the end of the run.
    """

    start: float = 0.0
    end: float | None = None

    def mask(self, t: FloatArray) -> NDArray[np.bool_]:
        """Which of the times ``t`` (s) lie in the window.

        Parameters
        ----------
        t
            Tick times, s.
        """
        return (t >= self.start - 1e-12) & (True if self.end is None else t < self.end - 1e-12)

    def describe(self) -> str:
        """The window as text, ``t ∈ [0, end) s``."""
        return f"t ∈ [{self.start:g}, {'end' if self.end is None else f'{self.end:g}'}) s"


@dataclasses.dataclass(frozen=True)
class Metrics:
    """Per joint: MSE of e in deg² (4.52), max |e| in deg, RMS and peak applied τ in N·m.

    Parameters
    ----------
    mse_deg2
        MSE of e per joint, deg² (4.52).
    max_abs_error_deg
        max |e| per joint, deg.
    rms_torque
        RMS applied torque per joint, N·m.
    peak_torque
        Peak |applied torque| per joint, N·m.
    samples
        The ticks in the window.
    saturation
        The share (0–1) of the window's ticks at the joint's torque limit, per joint; None where
        the limits were not given.
    """

    mse_deg2: FloatArray
    max_abs_error_deg: FloatArray
    rms_torque: FloatArray
    peak_torque: FloatArray
    samples: int
    saturation: FloatArray | None = None

    @property
    def saturated(self) -> bool:
        """Whether a joint spent more than :data:`SATURATED` of the window at its limit."""
        return self.saturation is not None and bool(np.any(self.saturation > SATURATED))

    def as_dict(self) -> dict[str, list[float] | int]:
        """The metrics as JSON-ready lists, as ``results.json`` holds them (``rms_torque_nm``,
        ``peak_torque_nm``, and ``saturation_share`` where known)."""
        out = {
            "mse_deg2": self.mse_deg2.tolist(),
            "max_abs_error_deg": self.max_abs_error_deg.tolist(),
            "rms_torque_nm": self.rms_torque.tolist(),
            "peak_torque_nm": self.peak_torque.tolist(),
            "samples": self.samples,
        }
        if self.saturation is not None:
            out["saturation_share"] = self.saturation.tolist()
        return out


def metrics(trace: Trace, window: Window, torque_limit: FloatArray | None = None) -> Metrics:
    """Metrics of ``trace`` over the control ticks inside ``window``.

    MSE = Σeᵢ²/n over the n sampled ticks (4.52), with e in degrees: the thesis states no unit,
    but with A = 90° only degrees fit its numbers.

    Parameters
    ----------
    trace
        A run's trace.
    window
        The evaluation window.
    torque_limit
        Each joint's torque limit, N·m, for the saturation share; None: not computed.
    """
    keep = window.mask(trace.t)
    if not keep.any():
        raise ValueError(f"no samples in the evaluation window {window.describe()} (run length {len(trace)} ticks)")
    e = np.degrees(trace.e[keep])
    tau = trace.tau[keep]
    return Metrics(
        mse_deg2=np.mean(e**2, axis=0),
        max_abs_error_deg=np.abs(e).max(axis=0),
        rms_torque=np.sqrt(np.mean(tau**2, axis=0)),
        peak_torque=np.abs(tau).max(axis=0),
        samples=int(keep.sum()),
        saturation=None if torque_limit is None else at_limit(tau, torque_limit).mean(axis=0),
    )


def pim(mse_baseline: FloatArray, mse: FloatArray) -> FloatArray:
    """Percentage improvement over the PD baseline, (MSE_PD − MSE_c)/MSE_PD × 100.

    This is the sign Tables 4.3–4.4 use (a better controller has a positive PIm); (4.53) prints
    the numerator the other way round.

    Parameters
    ----------
    mse_baseline
        The baseline's MSE per joint (PD's), deg².
    mse
        The controller's MSE per joint, deg².
    """
    return (np.asarray(mse_baseline) - np.asarray(mse)) / np.asarray(mse_baseline) * 100.0

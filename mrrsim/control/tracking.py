"""A tracking controller as it runs on the robot: measured angles and time in, torque out.

It owns the reference, the rate estimate and a control law, so it needs nothing from the
simulator; on hardware (the thesis's DSP loop) it is used the same way::

    controller = TrackingController(law, reference, period=0.01)
    controller.reset(q_measured)             # at t = 0, angles of shape (J,) or (B, J)
    while running:
        tau = controller.step(t, q_measured)  # joint-side N·m, same shape as q_measured
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mrrsim.control.compiled import CompiledTracking, chosen_path, compile_tracking
from mrrsim.control.laws import ControlLaw, JointState, Parts
from mrrsim.control.rate import RateEstimator
from mrrsim.control.reference import Reference

FloatArray = NDArray[np.float64]
#: What the controller itself adds to the law's parts in :attr:`TrackingController.last`.
_OWN_PARTS = frozenset({"q_d", "qd_d", "e", "e_dot", "qd_est", "tau"})


class TrackingController:
    """e = q_d(t) − q_meas, ė = q̇_d(t) − q̇_est (4.9), τ = law(e, ė) (with q_meas, q̇_est and
    q̇_d as its ``state`` for a law that ``reads_state``).

    ``rate_cutoff_hz`` filters the backward-difference rate estimate (None: unfiltered).
    ``kernels``: ``"numba"`` runs each tick compiled where the law compiles
    (:mod:`mrrsim.control.compiled`; the environment variable ``MRRSIM_KERNELS`` overrides it),
    ``"numpy"`` on the NumPy laws. After each :meth:`step`, :attr:`last` holds what the controller
    saw and computed (:attr:`blocks`: the same by rows, without merging a stack's parts); on the
    compiled path these are views of buffers that the next step overwrites.
    """

    def __init__(
        self,
        law: ControlLaw,
        reference: Reference,
        period: float,
        rate_cutoff_hz: float | None = None,
        kernels: str = "numba",
    ):
        chosen_path(kernels)
        self.law = law
        self.kernels = kernels
        self.compiled: CompiledTracking | None = None
        self.reference = reference
        self.period = float(period)
        self.rate = RateEstimator(period, rate_cutoff_hz)
        self.own: Parts = {}
        self.parts: Parts = {}
        self._single = False
        self._reads_state = getattr(law, "reads_state", False)

    def reset(self, q_measured: ArrayLike, t: float = 0.0) -> None:
        """Start at time ``t`` from angles of shape (J,) or (B, J), assuming the robot is on the reference's rate."""
        q = np.asarray(q_measured, dtype=float)
        self._single = q.ndim == 1
        q = np.atleast_2d(q)
        _, qd_ref = self.reference(t)
        self.rate.reset(q, np.broadcast_to(qd_ref, q.shape))
        self.law.reset(*q.shape)
        self.compiled = (
            compile_tracking(self.law, self.reference, self.rate, q) if chosen_path(self.kernels) == "numba" else None
        )
        if self.compiled is not None:
            self.own, self.parts = self.compiled.own, self.compiled.parts

    def step(self, t: float, q_measured: ArrayLike) -> FloatArray:
        """Joint-side torque for angles measured at time ``t``."""
        if isinstance(q_measured, np.ndarray) and q_measured.dtype == np.float64 and 1 <= q_measured.ndim <= 2:
            q = q_measured if q_measured.ndim == 2 else q_measured[None]
        else:
            q = np.atleast_2d(np.asarray(q_measured, dtype=float))
        if self.compiled is not None:
            tau = self.compiled.step(t, q)
            return tau[0].copy() if self._single else tau.copy()
        q_ref, qd_ref = self.reference(t)
        qd_est = self.rate(q)
        e, e_dot = q_ref - q, qd_ref - qd_est
        if self._reads_state:
            state = JointState(q, qd_est, np.broadcast_to(qd_ref, q.shape))
            tau, parts = self.law(e, e_dot, self.period, state=state)
        else:
            tau, parts = self.law(e, e_dot, self.period)
        self.own = {"q_d": q_ref[None], "qd_d": qd_ref[None], "e": e, "e_dot": e_dot, "qd_est": qd_est, "tau": tau}
        self.parts = parts
        return tau[0] if self._single else tau

    @property
    def last(self) -> Parts:
        """What the controller saw and computed at the last :meth:`step`: its own series and the law's parts."""
        return {**self.own, **self.parts}

    @property
    def blocks(self) -> list[tuple[slice | np.ndarray, Parts]]:
        """:attr:`last` as blocks of (batch rows, series) without merging: the controller's own
        series over every row, then the law's parts (a stack's by member)."""
        law = getattr(self.parts, "blocks", None) or [(slice(None), self.parts)]
        return [(slice(None), self.own), *law]

    def row_parts(self, row: int) -> frozenset[str] | None:
        """The keys of :attr:`last` that mean something for batch row ``row``; None: all of them."""
        own = getattr(self.law, "row_parts", lambda row: None)(row)
        return None if own is None else own | _OWN_PARTS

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

from mrrsim.control.laws import ControlLaw, Parts
from mrrsim.control.rate import RateFilter, difference
from mrrsim.control.reference import Reference
from mrrsim.control.runner import Runner, members_of

FloatArray = NDArray[np.float64]
#: What the controller itself adds to the law's parts in :attr:`TrackingController.last`.
_OWN_PARTS = frozenset({"q_d", "qd_d", "e", "e_dot", "qd_est", "tau"})


class TrackingController:
    """e = q_d(t) − q_meas, ė = q̇_d(t) − q̇_est (4.9), τ = law(e, ė) (with q_meas, q̇_est and
    q̇_d as its ``state`` for a law that ``reads_state``).

    Each tick is one kernel call per member of the law (:mod:`mrrsim.control.runner`), the reference, rate
    estimate and errors fused into it; a user's law without a kernel is called on its rows' errors.
    After each :meth:`step`, :attr:`last` holds what the controller saw and computed
    (:attr:`blocks`: the same by rows, without merging a stack's parts), views of buffers that the
    next step overwrites.

    Parameters
    ----------
    law
        The control law τ = law(e, ė).
    reference
        The reference q_d(t) and its rate.
    period
        The control period T, s.
    rate
        Estimates q̇ from the measured angles (:mod:`mrrsim.control.rate`); None: the backward
        difference at ``period``.
    """

    def __init__(self, law: ControlLaw, reference: Reference, period: float, rate: RateFilter | None = None):
        self.law = law
        self.runner: Runner | None = None
        self.reference = reference
        self.period = float(period)
        if not period > 0:
            raise ValueError(f"control period must be > 0, got {period}")
        self.rate = difference(self.period) if rate is None else rate
        self.own: Parts = {}
        self.parts: Parts = {}
        self._single = False

    def reset(self, q_measured: ArrayLike, t: float = 0.0) -> None:
        """Start at time ``t`` from angles of shape (J,) or (B, J), assuming the robot is on the reference's rate.

        Parameters
        ----------
        q_measured
            The measured angles, (J,) or (B, J), rad.
        t
            The start time, s.
        """
        q = np.asarray(q_measured, dtype=float)
        self._single = q.ndim == 1
        q = np.atleast_2d(q)
        _, qd_ref = self.reference(t)
        self.law.reset(*q.shape)
        initial = np.array(np.broadcast_to(qd_ref, q.shape), dtype=float)
        self.runner = Runner(members_of(self.law, q.shape[0]), *q.shape, self.reference, self.rate, initial)
        self.own, self.parts = self.runner.own, self.runner.parts

    def step(self, t: float, q_measured: ArrayLike, rate: FloatArray | None = None) -> FloatArray:
        """Joint-side torque for angles measured at time ``t``; ``rate``, the rates (B, J) an
        observer outside estimated, for the ``observer`` estimator to pass on.

        Parameters
        ----------
        t
            The tick's time, s.
        q_measured
            The measured angles, (J,) or (B, J), rad.
        rate
            The rates (B, J) an observer gave, rad/s; None: the controller's own estimate.
        """
        if isinstance(q_measured, np.ndarray) and q_measured.dtype == np.float64 and 1 <= q_measured.ndim <= 2:
            q = q_measured if q_measured.ndim == 2 else q_measured[None]
        else:
            q = np.atleast_2d(np.asarray(q_measured, dtype=float))
        if self.runner is None:
            raise RuntimeError("call reset() before the first step")
        tau = self.runner.step(t, q, rate=rate)
        return tau[0].copy() if self._single else tau.copy()

    @property
    def model_terms(self) -> frozenset[str]:
        """The robot's model terms the law needs each tick (:mod:`mrrsim.control.model_terms`), once reset."""
        return frozenset() if self.runner is None else self.runner.needs

    def supply(self, model) -> None:
        """Hand the controller what computes its law's model terms, after each :meth:`reset`:
        ``model(q, qd)`` is called each tick with the estimate (the measured angles and the rate
        estimate, (B, J)) and writes the terms of the rows that need them (:attr:`Runner.model_rows`)
        into :attr:`Runner.terms`. The loop's layer supplies one (:mod:`mrrsim.sim.model_terms`).

        Parameters
        ----------
        model
            ``model(q, qd) -> None``, writing the runner's terms.
        """
        if self.runner is None:
            raise RuntimeError("call reset() before supply()")
        self.runner.model = model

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
        """The keys of :attr:`last` that mean something for batch row ``row``; None: all of them.

        Parameters
        ----------
        row
            A batch row.
        """
        own = getattr(self.law, "row_parts", lambda row: None)(row)
        return None if own is None else own | _OWN_PARTS

"""A model-based rate observer: the robot's own dynamics predict each tick, the encoder corrects.

Each observed run has a copy of its model, a simulation with state of its own. Every control
period the copy is integrated from the observer's estimate (q̂, q̂̇) with the motor command the
actuator applied (zero-order hold, as the plant), at the plant's timestep:
MuJoCo's mass matrix M(q̂), bias forces c(q̂, q̂̇) + g(q̂), joint damping, friction loss and
armature, all at the estimate, never at the plant's state. That gives the prediction (q⁻, q̇⁻);
the measured angle corrects it with constant gains::

    r = q_meas − q⁻,    q̂ = q⁻ + L_q·r,    q̂̇ = q̇⁻ + L_v·r,    â = â + L_a·r,

(L_q, L_v) the steady-state α–β Kalman gains (:func:`mrrsim.control.rate.kalman`) for the model's
error as a piecewise-constant acceleration of std σ_a and the encoder's noise, L_a = 0: a
Luenberger observer whose prediction is the robot model (cf. an extended Kalman filter with its
gain frozen). With a disturbance state (``disturbance: acceleration``), â is a held acceleration
per joint that the model lacks (an unmodelled payload, friction, the disturbance τ_d), added to
the model's prediction over the period (q⁻ += â·T²/2, q̇⁻ += â·T), and (L_q, L_v, L_a) are the
α–β–γ gains for its rate of change of std σ_j: the estimate's error then obeys the α–β–γ
filter's error equation about the model's, and a constant unmodelled acceleration leaves no rate
bias (a disturbance observer; Radke & Gao, "A survey of state and disturbance observers for
practitioners", ACC 2006). Otherwise the disturbance is unknown to it, as to the controller.

Numba cannot call MuJoCo and the control layer does not import the robot, so the observer lives
in the loop's layer. Its model copies are simulations of the loop's own ``mujoco.batch.Batch``
(rows after the plant's), so that one step call per tick advances the plant and the predictions
together on the physics threads: the loop corrects the observer after each measurement
(compiled: :func:`mrrsim.sim.kernels.observed`) and hands q̂̇ to the controller
(:meth:`mrrsim.control.TrackingController.step`'s ``rate``), whose kernel then passes it through
(the ``observer`` rate estimator); :meth:`RateObserver.predict` loads the prediction's start
for that step.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from mrrsim.sim.kernels import loaded, observed

FloatArray = NDArray[np.float64]


class RateObserver:
    """The observer of ``rows`` of the loop's ``n_runs`` runs, with gains ``gains`` (runs, 3): L_q (1),
    L_v (1/s) and L_a (1/s²), over control periods of ``period`` s. ``qpos``, ``qvel`` and ``ctrl``
    are the bound state of its model copies (one simulation per observed run, in order, on the
    plant's timestep, stepped by the caller one control period after each :meth:`predict`);
    ``qadr`` and ``dadr`` place the controlled joints' angles and rates in them."""

    def __init__(
        self,
        rows: NDArray[np.intp],
        n_runs: int,
        gains: FloatArray,
        period: float,
        qpos: FloatArray,
        qvel: FloatArray,
        ctrl: FloatArray,
        qadr,
        dadr,
    ) -> None:
        self.rows = np.asarray(rows, dtype=np.intp)
        self.qpos, self.qvel, self.ctrl = qpos, qvel, ctrl
        self.qadr, self.dadr = np.arange(qpos.shape[1])[qadr], np.arange(qvel.shape[1])[dadr]
        self.gains = np.ascontiguousarray(gains, dtype=float)
        self.hold = np.array([period**2 / 2, period])
        self.q_hat = np.array(qpos[:, qadr])
        self.qd_hat = np.zeros_like(self.q_hat)
        self.a_hat = np.zeros_like(self.q_hat)
        self.own_of = np.full(n_runs, -1, dtype=np.intp)
        self.own_of[self.rows] = np.arange(len(self.rows))
        self.predicted = False

    def own(self, rows) -> NDArray[np.intp] | None:
        """The observer's indices of the loop's runs ``rows`` (an index or a slice of them), or
        None unless all of them are observed here."""
        own = np.atleast_1d(self.own_of[rows])
        return own if own.size and bool(np.all(own >= 0)) else None

    def start(self, own: NDArray[np.intp], qd0: FloatArray) -> None:
        """Start the observed runs ``own`` (:meth:`own`) at an assumed rate (the reference's),
        (runs, J); the first measurement will set the angle, and the disturbance starts at zero."""
        self.qd_hat[own] = qd0
        self.a_hat[own] = 0.0

    def correct(self, own: NDArray[np.intp], q_meas: FloatArray) -> FloatArray:
        """q̂̇ of the observed runs ``own`` after their measurement ``q_meas`` (runs, J) corrects the
        prediction of the last step; before the first, the measurement is taken as the angle and
        the assumed rate returned."""
        rate = np.empty(q_meas.shape)
        hat = self.q_hat, self.qd_hat, self.a_hat
        model = self.qpos, self.qvel, self.qadr, self.dadr  # the state after the step: (q⁻, q̇⁻) less â's part
        observed(q_meas, own, *model, *hat, self.gains, self.hold, self.predicted, rate)
        return rate

    def predict(self, ctrl: FloatArray) -> None:
        """Load the models' state for the next step: the estimate, with the loop's motor commands
        ``ctrl`` (its runs, nu) of the observed runs held over the period; the next :meth:`correct`
        completes the prediction."""
        loaded(self.q_hat, self.qd_hat, self.rows, ctrl, self.qpos, self.qvel, self.qadr, self.dadr, self.ctrl)
        self.predicted = True

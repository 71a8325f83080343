"""A model-based rate observer: the robot's own dynamics predict each tick, the encoder corrects.

Each observed run has a copy of its model in a second ``mujoco.batch.Batch``, with state of its
own. Every control period the copy is integrated from the observer's estimate (q̂, q̂̇) with the
motor command the actuator applied (zero-order hold, as the plant), at the plant's timestep:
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
in the loop's layer: the loop corrects it after each measurement and hands q̂̇ to the controller
(:meth:`mrrsim.control.TrackingController.step`'s ``rate``), whose kernel then passes it through
(the ``observer`` rate estimator), and predicts it with the physics step.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np
from mujoco.batch import Batch
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


class RateObserver:
    """The observer of ``rows`` of the loop's ``n_runs`` runs, on ``models`` (one per observed run, copied,
    at the plant's timestep), with gains ``gains`` (runs, 3): L_q (1), L_v (1/s) and L_a (1/s²), stepping
    ``substeps`` physics steps a control period on ``nthread`` threads (0: every CPU; each run's
    copy is stepped alone, so the count changes no result). ``qadr`` and ``dadr`` place the
    controlled joints' angles and rates in the model's arrays."""

    def __init__(
        self,
        rows: NDArray[np.intp],
        n_runs: int,
        models: list[mujoco.MjModel],
        gains: FloatArray,
        substeps: int,
        qadr,
        dadr,
        nthread: int = 1,
    ) -> None:
        self.rows, self.substeps, self.qadr, self.dadr = np.asarray(rows), substeps, qadr, dadr
        models = [copy.copy(m) for m in models]
        for m in models:
            m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_AUTORESET
        self.batch = Batch(models[0], len(models), nthread=nthread, persistent=True)
        self.batch.set_models(models)
        self.qpos, self.qvel, self.ctrl = (self.batch.bind(f) for f in ("qpos", "qvel", "ctrl"))
        self.period = models[0].opt.timestep * substeps
        self.gain_q, self.gain_v, self.gain_a = (np.asarray(gains, dtype=float)[:, i : i + 1] for i in range(3))
        self.q_hat = np.array(self.qpos[:, qadr])
        self.qd_hat = np.zeros_like(self.q_hat)
        self.a_hat = np.zeros_like(self.q_hat)
        self.own_of = np.full(n_runs, -1, dtype=np.intp)
        self.own_of[self.rows] = np.arange(len(self.rows))
        self.predicted = False

    def observes(self, rows) -> bool:
        """Whether the loop's runs ``rows`` (an index or a slice of them) are all observed here."""
        own = self.own_of[rows]
        return bool(own.size) and bool(np.all(own >= 0))

    def start(self, rows, qd0: FloatArray) -> None:
        """Start the loop's runs ``rows`` at an assumed rate (the reference's), (runs, J); the
        first measurement will set the angle, and the disturbance starts at zero."""
        self.qd_hat[self.own_of[rows]] = qd0
        self.a_hat[self.own_of[rows]] = 0.0

    def correct(self, rows, q_meas: FloatArray) -> FloatArray:
        """q̂̇ of the loop's runs ``rows`` after their measurement ``q_meas`` (runs, J); before the
        first prediction, the measurement is taken as the angle and the assumed rate returned."""
        own = self.own_of[rows]
        if self.predicted:
            innovation = q_meas - self.q_hat[own]
            self.q_hat[own] += self.gain_q[own] * innovation
            self.qd_hat[own] += self.gain_v[own] * innovation
            self.a_hat[own] += self.gain_a[own] * innovation
        else:
            self.q_hat[own] = q_meas
        return self.qd_hat[own]

    def predict(self, ctrl: FloatArray) -> None:
        """Integrate the models over one control period with motor commands ``ctrl`` (runs, nu),
        from the estimate, plus the held disturbance â; the result is the next tick's prediction."""
        self.qpos[:, self.qadr], self.qvel[:, self.dadr], self.ctrl[:] = self.q_hat, self.qd_hat, ctrl
        self.batch.step(nstep=self.substeps)
        self.q_hat[:] = self.qpos[:, self.qadr] + self.a_hat * (self.period**2 / 2)
        self.qd_hat[:] = self.qvel[:, self.dadr] + self.a_hat * self.period
        self.predicted = True

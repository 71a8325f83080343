"""The robot's model terms a controller asks for (:mod:`mrrsim.control.model_terms`), computed with
MuJoCo at the tick's estimate and handed to the controller's kernels as inputs.

Numba cannot call MuJoCo and the control layer does not import it, so the terms are computed here,
as the observer's prediction is. Each controller that needs them gets a :class:`ModelTerms`: one
``mujoco.batch.Batch`` over copies of the controller's own models (one per batch row that needs
them), written each tick with the estimate (q̂ the measured angles, q̂̇ the rate estimate) and
taken through MuJoCo's position and velocity stages: ``M`` (the joint-space inertia with the
armature, :func:`mujoco.mj_fullM`'s entries) and ``qfrc_bias`` = c(q̂, q̂̇) + g(q̂). g(q̂) is
``qfrc_bias`` of a second simulation per row at q̂ with zero velocity. The friction model's
coefficients are the model's ``dof_frictionloss`` (Coulomb) and ``dof_damping`` (viscous), constant.
"""

from __future__ import annotations

import copy
import time

import mujoco
import numpy as np
from mujoco.batch import Batch
from numpy.typing import NDArray

from mrrsim.control.model_terms import ModelScale
from mrrsim.control.workspace import as_slice
from mrrsim.robot import RobotReadout

FloatArray = NDArray[np.float64]


def scaled_model(model: mujoco.MjModel, scale: ModelScale) -> mujoco.MjModel:
    """A copy of ``model`` with the factors of ``scale`` on its bodies' mass and inertia, its joints'
    and motor rotors' armature, its joints' Coulomb friction (``frictionloss``) and damping.

    Parameters
    ----------
    model
        The model; not changed.
    scale
        The factors.
    """
    out = copy.copy(model)
    out.body_mass[:] = model.body_mass * scale.mass
    out.body_inertia[:] = model.body_inertia * scale.mass
    out.dof_armature[:] = model.dof_armature * scale.armature
    out.actuator_armature[:] = model.actuator_armature * scale.armature
    out.dof_frictionloss[:] = model.dof_frictionloss * scale.friction
    out.dof_damping[:] = model.dof_damping * scale.damping
    return out


#: What the terms do not depend on, switched off in the supplier's own copies of the models (the
#: collision search, the constraints, the passive forces, the sensors, the actuators): M and
#: qfrc_bias come out bit for bit as with them, about a fifth sooner.
_UNUSED = (
    mujoco.mjtDisableBit.mjDSBL_CONTACT, mujoco.mjtDisableBit.mjDSBL_CONSTRAINT, mujoco.mjtDisableBit.mjDSBL_SENSOR,
    mujoco.mjtDisableBit.mjDSBL_ACTUATION, mujoco.mjtDisableBit.mjDSBL_SPRING, mujoco.mjtDisableBit.mjDSBL_DAMPER,
)  # fmt: skip


def _lean(model: mujoco.MjModel) -> mujoco.MjModel:
    """A copy of ``model`` that computes only what the terms need (:data:`_UNUSED` off)."""
    out = copy.copy(model)
    for flag in _UNUSED:
        out.opt.disableflags |= flag
    return out


def dense_mass_index(model: mujoco.MjModel, dofs: NDArray[np.intp]) -> NDArray[np.intp]:
    """Where each entry (i, j) of M over ``dofs`` lies in MjData's sparse ``M`` (its lower triangle,
    rows by ``M_rowadr``/``M_colind``), (J, J); -1 where the two dofs share no entry (M is 0 there)."""
    index = np.full((len(dofs), len(dofs)), -1, dtype=np.intp)
    for a, i in enumerate(dofs):
        for b, j in enumerate(dofs):
            row, col = max(i, j), min(i, j)
            start = model.M_rowadr[row]
            columns = model.M_colind[start : start + model.M_rownnz[row]]
            hit = np.flatnonzero(columns == col)
            if hit.size:
                index[a, b] = start + hit[0]
    return index


class ModelTerms:
    """The model terms ``needs`` of batch rows ``rows``, from ``models`` (one per row, the controller's
    own), written into ``terms`` (the runner's buffers, :attr:`mrrsim.control.runner.Runner.terms`)
    when called with the estimate (q, q̇), each (B, J). :attr:`seconds` is the time spent in MuJoCo."""

    def __init__(
        self, models: list[mujoco.MjModel], rows: NDArray[np.intp], terms: dict, needs: frozenset[str], nthread: int = 1
    ):
        self.rows, self.terms, self.needs, self.seconds = as_slice(np.asarray(rows, dtype=np.intp)), terms, needs, 0.0
        readout = RobotReadout.from_model(models[0])
        self.qadr, self.dadr = as_slice(np.asarray(readout.qpos_adr)), as_slice(np.asarray(readout.dof_adr))
        self.dynamic = bool(needs & {"mass", "bias"})
        self.gravity = "gravity" in needs
        n = len(models)
        sims = [_lean(m) for m in models] * (int(self.dynamic) + int(self.gravity))
        self.batch = Batch(models[0], max(len(sims), 1), nthread=nthread)
        if sims:
            self.batch.set_models(sims)
        self.qpos, self.qvel = self.batch.bind("qpos"), self.batch.bind("qvel")
        self.mass, self.bias = self.batch.bind("M"), self.batch.bind("qfrc_bias")
        index = dense_mass_index(models[0], np.arange(models[0].nv)[self.dadr])
        self.full = bool(np.all(index >= 0))  # every entry of M over the joints is stored (a chain's are)
        self.index, self.mask = np.maximum(index, 0).ravel(), (index >= 0).astype(float)
        self.shape = (n, *index.shape)
        self.at_rest = slice(n if self.dynamic else 0, len(sims))  # the gravity simulations
        self.moving = slice(0, n if self.dynamic else 0)
        self.stage = mujoco.mjtStage.mjSTAGE_VEL if needs & {"bias", "gravity"} else mujoco.mjtStage.mjSTAGE_POS
        if "friction" in needs:
            friction = terms["friction"]
            for b, m in zip(np.arange(friction.shape[0])[self.rows], models):
                friction[b, :, 0], friction[b, :, 1] = m.dof_frictionloss[self.dadr], m.dof_damping[self.dadr]

    def __call__(self, q: FloatArray, qd: FloatArray) -> None:
        """Write the terms of :attr:`rows` at the estimate q (rad) and q̇ (rad/s), each (B, J)."""
        if not (self.dynamic or self.gravity):
            return
        start = time.perf_counter()
        rows, qadr, dadr = self.rows, self.qadr, self.dadr
        q_rows = q[rows]
        if self.dynamic:
            self.qpos[self.moving, qadr] = q_rows
            self.qvel[self.moving, dadr] = qd[rows]
        if self.gravity:
            self.qpos[self.at_rest, qadr] = q_rows
            self.qvel[self.at_rest, dadr] = 0.0
        self.batch.forward(stage=self.stage)
        if "bias" in self.needs:
            self.terms["bias"][rows] = self.bias[self.moving][:, dadr]
        if "mass" in self.needs:
            dense = self.mass[self.moving].take(self.index, axis=1).reshape(self.shape)
            self.terms["mass"][rows] = dense if self.full else dense * self.mask
        if self.gravity:
            self.terms["gravity"][rows] = self.bias[self.at_rest][:, dadr]
        self.seconds += time.perf_counter() - start


def supply(groups, runs, nthread: int = 1) -> list[ModelTerms]:
    """Give every controller of ``groups`` (:class:`~mrrsim.sim.groups.ControllerGroups`, reset) whose
    law needs model terms a :class:`ModelTerms` over its runs' ``control_model`` (its Batch on
    ``nthread`` threads); the providers made."""
    made = []
    for controller, members in zip(groups.controllers, groups.members):
        runner = controller.runner
        if runner is None or not runner.needs:
            continue
        indices = np.arange(len(runs))[members][runner.model_rows]
        missing = [int(i) for i in indices if runs[i].control_model is None]
        if missing:
            raise ValueError(
                f"run {missing[0]}: its law needs the robot's model ({', '.join(sorted(runner.needs))}) and the run "
                "holds no control_model"
            )
        models = [runs[i].control_model for i in indices]
        provider = ModelTerms(models, runner.model_rows, runner.terms, runner.needs, nthread)
        controller.supply(provider)
        made.append(provider)
    return made

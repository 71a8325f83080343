"""Model readouts that later layers need, looked up once from a compiled robot.

Joint ids and addresses, actuator gear and limits, the payload and the geoms for drawing all
come from here, so that no other layer looks up names in the model. Which joints are
controlled, in which order, and which body is the payload, the model says itself
(:mod:`mrrsim.robot.metadata`), whether it was assembled from modules or read from a file.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from mrrsim.robot.metadata import read_metadata


def joint_label(name: str) -> str:
    """The label a joint goes by in tables and recordings: a module joint's instance
    (``base/joint1/link1/joint2/hinge`` -> ``joint2``), any other joint its own name."""
    return name.split("/")[-2] if name.endswith("/hinge") else name


@dataclasses.dataclass(frozen=True)
class JointReadout:
    """One actuated joint module."""

    module: str
    """The joint's label: its module instance, or the file's joint name (:func:`joint_label`)."""
    joint_id: int
    """The joint's id in the model."""
    qpos_adr: int
    """Its address in ``qpos``."""
    dof_adr: int
    """Its address in ``qvel``."""
    actuator_id: int
    """Its motor's actuator id."""
    gear: float
    """The gear ratio N (100 for a 100:1 drive): joint torque = N × motor torque."""
    torque_limit: float
    """Output (joint-side) torque limit, N·m."""
    motor_torque_limit: float
    """Motor command limit, N·m motor side (= torque_limit / gear)."""


@dataclasses.dataclass(frozen=True)
class GeomTable:
    """Every geom, for drawing: MuJoCo type, size, rgba, the body it moves with, local pose."""

    ids: np.ndarray
    types: np.ndarray
    sizes: np.ndarray
    rgba: np.ndarray
    body_ids: np.ndarray
    pos: np.ndarray
    quat: np.ndarray
    names: tuple[str, ...]


@dataclasses.dataclass(frozen=True)
class RobotReadout:
    """Where a compiled robot keeps what the loop reads and writes: each controlled joint, the payload, the
    geoms."""

    joints: tuple[JointReadout, ...]
    """The controlled joints, in control order."""
    payload_body: int | None
    """Body id of the payload, if the robot names one."""
    payload_inertia_per_kg: np.ndarray | None
    """The payload's principal inertia per kg of its mass, kg·m²/kg."""
    geoms: GeomTable
    """Every geom's body, type, size and colour, for the recordings' scene."""

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> RobotReadout:
        """The readout of a model built by :func:`mrrsim.robot.build` (its :mod:`~mrrsim.robot.metadata`).

        Parameters
        ----------
        model
            A model :func:`mrrsim.robot.build` compiled.
        """
        names, payload = read_metadata(model)
        motors = {
            int(model.actuator_trnid[a, 0]): a
            for a in range(model.nu)
            if model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT
        }
        joints = []
        for name in names:
            j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if j < 0 or j not in motors:
                raise ValueError(f"controlled joint {name!r} is not in the model, or has no actuator")
            motor = motors[j]
            joints.append(
                JointReadout(
                    module=joint_label(name),
                    joint_id=j,
                    qpos_adr=int(model.jnt_qposadr[j]),
                    dof_adr=int(model.jnt_dofadr[j]),
                    actuator_id=motor,
                    gear=float(model.actuator_gear[motor, 0]),
                    torque_limit=float(model.jnt_actfrcrange[j, 1]),
                    motor_torque_limit=float(model.actuator_ctrlrange[motor, 1]),
                )
            )
        payload_body = None if payload is None else mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, payload[0])
        ids = np.arange(model.ngeom)
        geoms = GeomTable(
            ids=ids,
            types=model.geom_type.copy(),
            sizes=model.geom_size.copy(),
            rgba=model.geom_rgba.copy(),
            body_ids=model.geom_bodyid.copy(),
            pos=model.geom_pos.copy(),
            quat=model.geom_quat.copy(),
            names=tuple(model.geom(g).name for g in ids),
        )
        return cls(tuple(joints), payload_body, None if payload is None else payload[1], geoms)

    @property
    def n_joints(self) -> int:
        """J, the controlled joints."""
        return len(self.joints)

    def _column(self, field: str) -> np.ndarray:
        return np.array([getattr(j, field) for j in self.joints])

    qpos_adr = property(lambda self: self._column("qpos_adr"), doc="qpos address of each joint")
    dof_adr = property(lambda self: self._column("dof_adr"), doc="dof address of each joint")
    actuator_ids = property(lambda self: self._column("actuator_id"), doc="actuator id of each joint")
    gear = property(lambda self: self._column("gear"), doc="gear ratio of each joint")
    torque_limit = property(lambda self: self._column("torque_limit"), doc="output torque limit of each joint, N·m")

    def set_payload_mass(self, model: mujoco.MjModel, mass: float) -> None:
        """Give ``model``'s payload body ``mass`` kg, its inertia scaled with it.

        Parameters
        ----------
        model
            The model to change.
        mass
            The payload's new mass, kg.
        """
        if self.payload_body is None:
            raise ValueError("a payload change was scheduled, but the robot has no payload")
        model.body_mass[self.payload_body] = mass
        model.body_inertia[self.payload_body] = mass * self.payload_inertia_per_kg
        mujoco.mj_setConst(model, mujoco.MjData(model))

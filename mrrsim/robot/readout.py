"""Model readouts that later layers need, looked up once from a compiled robot.

Joint ids and addresses, actuator gear and limits, the frame body of every module instance,
the payload, and the geoms for drawing all come from here, so that no other layer looks up
names in the model. Instances are recognised from PyMJCF's namespaced names: the attachment
frame of instance ``joint2`` is a body named ``…/joint2/``, its hinge ``…/joint2/hinge`` and its
motor ``…/joint2/motor``.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np


def _instance(name: str) -> str:
    """``base/joint1/link1/joint2/hinge`` -> ``joint2``."""
    return name.rstrip("/").split("/")[-2] if not name.endswith("/") else name.rstrip("/").split("/")[-1]


@dataclasses.dataclass(frozen=True)
class JointReadout:
    """One actuated joint module."""

    module: str
    joint_id: int
    qpos_adr: int
    dof_adr: int
    actuator_id: int
    gear: float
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
    joints: tuple[JointReadout, ...]
    frames: dict[str, int]
    """Module instance -> body id of its attachment frame (its input interface)."""
    payload_geoms: dict[str, int]
    """Payload instance -> geom id of its mass."""
    geoms: GeomTable

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> RobotReadout:
        joints = []
        for j in range(model.njnt):
            name = model.joint(j).name
            if not name.endswith("/hinge"):
                continue
            motor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name[: -len("hinge")] + "motor")
            if motor < 0:
                raise ValueError(f"joint {name!r} has no motor")
            joints.append(
                JointReadout(
                    module=_instance(name),
                    joint_id=j,
                    qpos_adr=int(model.jnt_qposadr[j]),
                    dof_adr=int(model.jnt_dofadr[j]),
                    actuator_id=motor,
                    gear=float(model.actuator_gear[motor, 0]),
                    torque_limit=float(model.jnt_actfrcrange[j, 1]),
                    motor_torque_limit=float(model.actuator_ctrlrange[motor, 1]),
                )
            )
        frames = {_instance(model.body(b).name): b for b in range(model.nbody) if model.body(b).name.endswith("/")}
        payload = {}
        for g in range(model.ngeom):
            name = model.geom(g).name
            body = model.body(model.geom_bodyid[g]).name
            if name.endswith("/mass") and body.endswith("/payload"):
                payload[_instance(name)] = g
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
        return cls(tuple(joints), frames, payload, geoms)

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    def _column(self, field: str) -> np.ndarray:
        return np.array([getattr(j, field) for j in self.joints])

    qpos_adr = property(lambda self: self._column("qpos_adr"), doc="qpos address of each joint")
    dof_adr = property(lambda self: self._column("dof_adr"), doc="dof address of each joint")
    actuator_ids = property(lambda self: self._column("actuator_id"), doc="actuator id of each joint")
    gear = property(lambda self: self._column("gear"), doc="gear ratio of each joint")
    torque_limit = property(lambda self: self._column("torque_limit"), doc="output torque limit of each joint, N·m")

    def set_payload_mass(self, model: mujoco.MjModel, mass: float) -> None:
        """Give ``model``'s payload module (its first) ``mass`` kg, its box inertia scaled with it."""
        if not self.payload_geoms:
            raise ValueError("a payload change was scheduled, but the robot has no payload module")
        geom = next(iter(self.payload_geoms.values()))
        body = int(model.geom_bodyid[geom])
        # The payload module is one box: its inertia per kg about its centre follows from its size.
        a, b, c = (2 * model.geom_size[geom]) ** 2
        model.body_mass[body] = mass
        model.body_inertia[body] = mass * (np.array([b + c, a + c, a + b]) / 12.0)
        mujoco.mj_setConst(model, mujoco.MjData(model))

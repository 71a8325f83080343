"""How a controlled joint is driven: the plant-parameter keys that every robot's joints share.

The same six keys address a joint of a module robot (``robots.*.joints.joint1.friction``) and a
joint of a robot from an MJCF or URDF file (``robots.*.joints.shoulder.friction``); sweeps,
tuning and ``mrrsim identify`` use them, and ``robots.*.payload.mass`` addresses the payload.
A field left ``None`` keeps the model's own value.

Transmission follows MuJoCo 4's actuator model: the control is the motor torque (N·m, motor
side), the joint sees ``gear_ratio`` times it, and ``rotor_inertia`` sits on the actuator
(``armature``), which MuJoCo reflects onto the joint as gear²·rotor_inertia. ``armature`` is
inertia added on the joint itself. The two enter the dynamics only through
``armature + gear_ratio²·rotor_inertia``, so data cannot separate them (nor the gear ratio from the
rotor inertia).
"""

from __future__ import annotations

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

#: The plant-parameter keys of a joint, with their units.
DRIVE_UNITS = {
    "gear_ratio": "-",
    "rotor_inertia": "kg·m²",
    "armature": "kg·m²",
    "friction": "N·m",
    "damping": "N·m·s/rad",
    "torque_limit": "N·m",
}


class DriveParams(BaseModel):
    """Overrides of one joint's drive; ``None`` keeps the model's value."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True)

    gear_ratio: float | None = Field(None, gt=0, description="reduction N of the drive (the joint sees N·ctrl)")
    rotor_inertia: float | None = Field(
        None, ge=0, description="motor rotor + gearbox input inertia, kg·m², motor side (reflected ×N²)"
    )
    armature: float | None = Field(None, ge=0, description="inertia added on the joint itself, kg·m², joint side")
    damping: float | None = Field(None, ge=0, description="viscous friction at the output, N·m·s/rad")
    friction: float | None = Field(None, ge=0, description="Coulomb friction at the output (frictionloss), N·m")
    torque_limit: float | None = Field(None, gt=0, description="output torque limit, N·m")


def apply_drive(joint: mujoco.MjsJoint, actuator: mujoco.MjsActuator, drive: DriveParams) -> None:
    """Write ``drive``'s non-``None`` values into an MjSpec joint and its actuator, and keep the
    motor command range at the torque limit over the gear ratio."""
    if drive.gear_ratio is not None:
        actuator.gear[0] = drive.gear_ratio
    if drive.rotor_inertia is not None:
        actuator.armature = drive.rotor_inertia
    if drive.armature is not None:
        joint.armature = drive.armature
    if drive.damping is not None:
        joint.damping[0] = drive.damping
    if drive.friction is not None:
        joint.frictionloss = drive.friction
    if drive.torque_limit is not None:
        joint.actfrclimited = mujoco.mjtLimited.mjLIMITED_TRUE
        joint.actfrcrange = np.array([-drive.torque_limit, drive.torque_limit])
    limit = float(joint.actfrcrange[1])
    actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    actuator.ctrlrange = np.array([-limit, limit]) / actuator.gear[0]


def drive_values(model: mujoco.MjModel, joint_id: int, actuator_id: int) -> dict[str, float]:
    """The six drive values of a compiled joint and its actuator, in :data:`DRIVE_UNITS`' units."""
    dof = int(model.jnt_dofadr[joint_id])
    return {
        "gear_ratio": float(model.actuator_gear[actuator_id, 0]),
        "rotor_inertia": float(model.actuator_armature[actuator_id]),
        "armature": float(model.dof_armature[dof]),
        "friction": float(model.dof_frictionloss[dof]),
        "damping": float(model.dof_damping[dof]),
        "torque_limit": float(model.jnt_actfrcrange[joint_id, 1]),
    }

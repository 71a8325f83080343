"""The joint module: a motor and harmonic drive turning an output flange about the local z axis.

Transmission dynamics follow MuJoCo 4's actuator model: the motor's control is its own torque
(N·m, motor side); the joint sees ``gear_ratio`` times it; the rotor inertia sits on the
actuator (``armature``), so the joint's inertia grows by gear²·rotor_inertia. Viscous damping,
Coulomb friction (``frictionloss``) and the torque limit act at the output. The motor command
range is the output torque limit divided by the gear ratio, kept consistent here whichever of
the two a config overrides.
"""

from __future__ import annotations

import math

import numpy as np

from pydantic import Field

from mrrsim.robot.drive import DriveParams
from mrrsim.robot.modules._kind import ModuleKind, ModuleParams, Parameter


class JointParams(DriveParams, ModuleParams):
    """The drive's keys (:class:`~mrrsim.robot.drive.DriveParams`), and the module's range and masses."""

    range_deg: float | None = Field(None, gt=0, le=180, description="symmetric joint range ±, degrees")
    housing_mass: float | None = Field(None, gt=0, description="mass of the housing, kg")
    output_mass: float | None = Field(None, gt=0, description="mass of the output flange, kg")


def _apply(part, p: JointParams) -> None:
    hinge, motor = part.find("joint", "hinge"), part.find("actuator", "motor")
    if p.gear_ratio is not None:
        motor.gear = [p.gear_ratio]
    if p.rotor_inertia is not None:
        motor.armature = p.rotor_inertia
    if p.armature is not None:
        hinge.armature = p.armature
    if p.damping is not None:
        hinge.damping = p.damping
    if p.friction is not None:
        hinge.frictionloss = p.friction
    if p.torque_limit is not None:
        hinge.actuatorfrcrange = [-p.torque_limit, p.torque_limit]
    if p.range_deg is not None:
        hinge.range = [-math.radians(p.range_deg), math.radians(p.range_deg)]
    if p.housing_mass is not None:
        part.find("geom", "housing").mass = p.housing_mass
    if p.output_mass is not None:
        part.find("geom", "flange").mass = p.output_mass
    limit = hinge.actuatorfrcrange[1]
    motor.ctrlrange = [-limit / motor.gear[0], limit / motor.gear[0]]


def _scalar(value) -> float:
    """An MJCF attribute that PyMJCF may hold as an array (damping is a polynomial in MuJoCo 4)."""
    return float(np.ravel(value)[0])


def _hinge(part):
    return part.find("joint", "hinge")


def _motor(part):
    return part.find("actuator", "motor")


JOINT = ModuleKind(
    name="joint",
    xml="joint.xml",
    params=JointParams,
    apply=_apply,
    parameters=(
        Parameter("gear_ratio", "-", lambda part: float(_motor(part).gear[0])),
        Parameter("rotor_inertia", "kg·m²", lambda part: _scalar(_motor(part).armature)),
        Parameter(
            "reflected_inertia", "kg·m²", lambda part: _scalar(_motor(part).armature) * float(_motor(part).gear[0]) ** 2
        ),
        Parameter("armature", "kg·m²", lambda part: _scalar(_hinge(part).armature or 0.0)),
        Parameter("damping", "N·m·s/rad", lambda part: _scalar(_hinge(part).damping)),
        Parameter("friction", "N·m", lambda part: _scalar(_hinge(part).frictionloss)),
        Parameter("torque_limit", "N·m", lambda part: float(_hinge(part).actuatorfrcrange[1])),
        Parameter("motor_torque_limit", "N·m", lambda part: float(_motor(part).ctrlrange[1])),
        Parameter("range_deg", "deg", lambda part: math.degrees(_hinge(part).range[1])),
        Parameter("housing_mass", "kg", lambda part: float(part.find("geom", "housing").mass)),
        Parameter("output_mass", "kg", lambda part: float(part.find("geom", "flange").mass)),
    ),
)

"""The identification model of a robot, and its plant parameters as ``mujoco.sysid`` parameters.

The identification model is the robot's own model with each controlled joint's actuator taking
the *joint-side* torque the log holds (gear 1, no command limit: the logged torque was already
limited), so the rotor's reflected inertia rotor_inertia·gear² sits on that actuator. A
parameter key is the plant-parameter key scheme of :mod:`mrrsim.robot.drive`, relative to the
robot: ``joints.<joint>.<key>`` (``*`` for every controlled joint) with ``<key>`` one of
``friction``, ``damping``, ``armature``, ``rotor_inertia`` and ``gear_ratio``, and ``payload.mass``.
The gear ratio enters the replay only through gear²·rotor_inertia, so it cannot be told apart from
the rotor inertia; it is accepted so that the report can say so.
"""

from __future__ import annotations

import dataclasses

import mujoco
from mujoco import sysid

from mrrsim.robot import RobotReadout
from mrrsim.robot.drive import DRIVE_UNITS, drive_values
from mrrsim.robot.file_robot import set_payload

JOINT_KEYS = ("friction", "damping", "armature", "rotor_inertia", "gear_ratio")
PAYLOAD_KEY = "payload.mass"


@dataclasses.dataclass
class _Drive:
    """A controlled joint's inertia terms, shared by its rotor and gear parameters' modifiers."""

    joint: str
    actuator: str
    rotor_inertia: float
    gear_ratio: float

    def reflect(self, spec: mujoco.MjSpec) -> None:
        spec.actuator(self.actuator).armature = self.rotor_inertia * self.gear_ratio**2


@dataclasses.dataclass
class PlantModel:
    """The identification spec, the robot's readout, and the nominal value of every key."""

    spec: mujoco.MjSpec
    """The robot's MjSpec, with its parameters exposed to ``mujoco.sysid``."""
    readout: RobotReadout
    """Where each controlled joint lives in the model."""
    joint_names: list[str]
    """The controlled joints' names in the model, in control order."""
    nominal: dict[str, float]
    """The nominal value of every key."""
    drives: dict[str, _Drive]
    """Each controlled joint's drive, by label."""
    payload: str | None
    """The payload body's name, if the robot has one."""

    @property
    def labels(self) -> list[str]:
        """The controlled joints' labels, in control order."""
        return [j.module for j in self.readout.joints]

    @staticmethod
    def unit(key: str) -> str:
        """The unit of a parameter key.

        Parameters
        ----------
        key
            A parameter key.
        """
        return "kg" if key == PAYLOAD_KEY else DRIVE_UNITS[key.rsplit(".", 1)[1]]

    def expand(self, key: str) -> list[str]:
        """``key`` with ``*`` spelled out per controlled joint; an error names what is allowed.

        Parameters
        ----------
        key
            A parameter key, ``*`` for every joint allowed.
        """
        if key == PAYLOAD_KEY:
            if PAYLOAD_KEY not in self.nominal:
                raise ValueError(f"{key}: the robot names no payload")
            return [key]
        parts = key.split(".")
        if len(parts) != 3 or parts[0] != "joints" or parts[2] not in JOINT_KEYS:
            raise ValueError(f"{key}: expected joints.<joint>.<{'|'.join(JOINT_KEYS)}> or {PAYLOAD_KEY}")
        if parts[1] == "*":
            return [f"joints.{label}.{parts[2]}" for label in self.labels]
        if parts[1] not in self.labels:
            raise ValueError(f"{key}: the robot has no controlled joint {parts[1]!r} (its joints: {self.labels})")
        return [key]

    def parameter(self, key: str, low: float, high: float) -> sysid.Parameter:
        """The sysid parameter of ``key``, starting at its nominal value, with its modifier, in units
        of its bounds' width (``high - low``): the solver's finite-difference steps are relative to
        max(1, |x|), which for a parameter of 1e-5 kg·m² in SI would be far too large a move, and for
        one at 0 far too small.

        Parameters
        ----------
        key
            A parameter key.
        low, high
            Its bounds, in the key's unit.
        """
        value = self.nominal[key]
        if not low <= value <= high:
            raise ValueError(f"{key}: the robot's value {value:g} is outside the bounds [{low:g}, {high:g}]")
        width = high - low
        apply = self._modifier(key)
        return sysid.Parameter(
            key, value / width, low / width, high / width, modifier=lambda spec, p: apply(spec, float(p.value[0]) * width)
        )

    def _modifier(self, key: str):
        if key == PAYLOAD_KEY:
            per_kg = self.readout.payload_inertia_per_kg

            def payload(spec: mujoco.MjSpec, value: float) -> None:
                body = spec.body(self.payload)  # its explicit inertial set by plant_model
                body.mass = value
                body.inertia = per_kg * value

            return payload
        _, label, name = key.split(".")
        drive = self.drives[label]

        def joint(spec: mujoco.MjSpec, value: float) -> None:
            if name in ("rotor_inertia", "gear_ratio"):
                setattr(drive, name, value)
                drive.reflect(spec)
            elif name == "armature":
                spec.joint(drive.joint).armature = value
            elif name == "damping":
                spec.joint(drive.joint).damping[0] = value
            else:
                spec.joint(drive.joint).frictionloss = value

        return joint


def plant_model(spec: mujoco.MjSpec, physics_dt: float) -> PlantModel:
    """The identification model of a robot from its spec (:func:`mrrsim.robot.robot_spec`), edited in
    place, stepped at ``physics_dt`` (s), as the loop steps it.

    Parameters
    ----------
    spec
        The robot's MjSpec.
    physics_dt
        The physics timestep, s.
    """
    spec.option.timestep = physics_dt
    model = spec.compile()
    readout = RobotReadout.from_model(model)
    nominal, drives, names, payload = {}, {}, [], None
    for j in readout.joints:
        joint_name = model.joint(j.joint_id).name
        actuator_name = model.actuator(j.actuator_id).name
        names.append(joint_name)
        values = drive_values(model, j.joint_id, j.actuator_id)
        for key in JOINT_KEYS:
            nominal[f"joints.{j.module}.{key}"] = values[key]
        drives[j.module] = _Drive(joint_name, actuator_name, values["rotor_inertia"], values["gear_ratio"])
        actuator = spec.actuator(actuator_name)
        actuator.gear[0] = 1.0
        actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        drives[j.module].reflect(spec)
    if readout.payload_body is not None:
        nominal[PAYLOAD_KEY] = float(model.body_mass[readout.payload_body])
        payload = model.body(readout.payload_body).name
        set_payload(spec.body(payload), model, nominal[PAYLOAD_KEY], readout.payload_inertia_per_kg)
    return PlantModel(spec, readout, names, nominal, drives, payload)

"""What a built robot model says about itself, in MuJoCo's ``<custom>`` fields.

Every robot mrrsim builds (from modules or from a file) carries, in the compiled model:

- ``mrrsim_joints`` (text): the controlled joints' names in control order, ``|``-separated;
- ``mrrsim_payload`` (text, optional): the payload's body;
- ``mrrsim_payload_inertia`` (numeric, 3, optional): the payload's principal inertia per kg of its
  mass, kg·m²/kg, so that a payload change can scale it (also from a massless payload).

:class:`~mrrsim.robot.readout.RobotReadout` reads them back: one rule for every robot.
"""

from __future__ import annotations

import mujoco
import numpy as np

JOINTS, PAYLOAD, PAYLOAD_INERTIA = "mrrsim_joints", "mrrsim_payload", "mrrsim_payload_inertia"
_SEP = "|"


def entries(joints: list[str], payload: tuple[str, np.ndarray] | None) -> list[tuple[str, str, str | list[float]]]:
    """The ``(kind, name, data)`` custom entries of a robot: ``kind`` is ``text`` or ``numeric``."""
    if any(_SEP in j for j in joints):
        raise ValueError(f"joint names must not contain {_SEP!r}: {joints}")
    out: list[tuple[str, str, str | list[float]]] = [("text", JOINTS, _SEP.join(joints))]
    if payload is not None:
        body, per_kg = payload
        out += [("text", PAYLOAD, body), ("numeric", PAYLOAD_INERTIA, [float(v) for v in per_kg])]
    return out


def write_metadata(spec: mujoco.MjSpec, joints: list[str], payload: tuple[str, np.ndarray] | None) -> None:
    """Write the entries into ``spec``, replacing any it already holds (a model mrrsim exported)."""
    for item in [*spec.texts, *spec.numerics]:
        if item.name in (JOINTS, PAYLOAD, PAYLOAD_INERTIA):
            spec.delete(item)
    for kind, name, data in entries(joints, payload):
        if kind == "text":
            spec.add_text(name=name, data=data)
        else:
            spec.add_numeric(name=name, data=data, size=len(data))


def _text(model: mujoco.MjModel, name: str) -> str | None:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    if i < 0:
        return None
    adr, size = int(model.text_adr[i]), int(model.text_size[i])
    return bytes(model.text_data[adr : adr + size - 1]).decode()


def read_metadata(model: mujoco.MjModel) -> tuple[list[str], tuple[str, np.ndarray] | None]:
    """The controlled joints' names and the payload (body, inertia per kg) of a built model."""
    joints = _text(model, JOINTS)
    if joints is None:
        raise ValueError(f"this model was not built by mrrsim (it has no {JOINTS} text): build it with mrrsim.robot.build")
    body = _text(model, PAYLOAD)
    payload = None
    if body is not None:
        i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, PAYLOAD_INERTIA)
        adr = int(model.numeric_adr[i])
        payload = (body, model.numeric_data[adr : adr + 3].copy())
    return joints.split(_SEP) if joints else [], payload

"""Which of a Trace's series go into which recorded channel, and back.

A Trace splits into three channel groups, one message per group per control tick:

- ``joint_state``: ``t`` and, per joint, ``q``, ``qd``, ``q_meas``, ``q_d``, ``qd_d`` and the true
  errors ``e = q_d − q`` and ``e_dot = q̇_d − q̇`` (derived, for plotting; not read back);
- ``control``: the applied torque ``tau``, the controller's ``tau_cmd``, the disturbance ``tau_d``,
  and every part of the control law whose name starts with ``u_`` (``u_pd``, ``u_fuzzy``; a law
  that reports the compensator of (4.22) as ``u_e`` gets it recorded too);
- ``controller``: every other internal the controller reports (its measured ``e``, ``e_dot``,
  ``qd_est``, the normalised inputs, the lower and upper firing strengths ``f_lower``/``f_upper``,
  the adapted Θ as ``theta``, …).

The MCAP and Rerun writers both take their series from :func:`channel_fields`, and
:func:`trace_from_channels` rebuilds the Trace from the groups, so the recordings hold
everything a Trace holds. Units are SI: rad, rad/s, N·m joint side, s.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mrrsim.sim import Trace

GROUPS = ("joint_state", "control", "controller")
Groups = dict[str, dict[str, np.ndarray]]
"""Group -> series name -> array with the tick as first axis."""
_JOINT_STATE = ("q", "qd", "q_meas", "q_d", "qd_d")
_CONTROL = ("tau", "tau_cmd", "tau_d")
_DERIVED = ("e", "e_dot")

#: What each recorded series is, with its unit; series a controller adds are described generically.
DESCRIPTIONS = {
    "t": "time of the control tick, s",
    "q": "joint angle, rad",
    "qd": "joint rate, rad/s",
    "q_meas": "angle the encoder reported, rad",
    "q_d": "reference angle, rad",
    "qd_d": "reference rate, rad/s",
    "e": "true tracking error q_d − q (4.9), rad",
    "e_dot": "true rate error q̇_d − q̇, rad/s",
    "tau": "applied joint-side torque after delay and saturation, N·m",
    "tau_cmd": "the controller's torque command, N·m",
    "tau_d": "disturbance torque, N·m",
    "u_pd": "PD part of the torque (4.23), N·m",
    "u_fuzzy": "fuzzy part of the torque, u_Fuzzy = K_u·XΘ (4.25), N·m",
    "u_e": "compensator part of the torque (4.22), N·m",
    "f_lower": "lower firing strength of each rule",
    "f_upper": "upper firing strength of each rule",
    "theta": "consequent parameters Θ = [a¹₁ … aᴹ₁, a¹₂ … aᴹ₂] (4.27)",
    "qd_est": "rate the controller estimated from the measured angles, rad/s",
    "e_n": "normalised error input of the fuzzy system",
    "e_dot_n": "normalised error-rate input of the fuzzy system",
    "r": "filtered error r = ė + Λe (4.10), rad/s",
}


def channel_fields(trace: Trace) -> Groups:
    """Group -> series name -> array with the tick as first axis (``t`` is (T,), joints (T, J, …))."""
    joint_state = {"t": trace.t, **{k: getattr(trace, k) for k in _JOINT_STATE + _DERIVED}}
    parts = {k: v for k, v in trace.controller.items() if k.startswith("u_")}
    rest = {k: v for k, v in trace.controller.items() if not k.startswith("u_")}
    return {
        "joint_state": joint_state,
        "control": {**{k: getattr(trace, k) for k in _CONTROL}, **parts},
        "controller": rest,
    }


def trace_from_channels(groups: Groups, failure: str | None = None) -> Trace:
    """The Trace whose :func:`channel_fields` are ``groups`` (the derived errors are dropped)."""
    joint_state, control = groups["joint_state"], groups["control"]
    controller = {k: v for k, v in control.items() if k not in _CONTROL}
    controller.update(groups.get("controller", {}))
    return Trace(
        t=joint_state["t"],
        **{k: joint_state[k] for k in _JOINT_STATE},
        **{k: control[k] for k in _CONTROL},
        controller=controller,
        failure=failure,
    )


#: The key of a per-joint object that holds one joint's vector (rules, Θ's entries): Foxglove's
#: JSON-Schema support has no arrays of arrays, so a (joints × K) series is recorded as an array
#: of objects, ``theta: [{values: [...]}, ...]``, plotted as ``/controller.theta[0].values[4]``.
VECTOR = "values"


def json_schema(group: str, fields: dict[str, np.ndarray]) -> dict[str, Any]:
    """JSON Schema of one group's per-tick message: a number per scalar, an array per joint, and
    an array of per-joint objects ``{values: [...]}`` per joint vector (the subset Foxglove parses)."""
    properties = {}
    for name, values in fields.items():
        node: dict[str, Any] = {"type": "number"}
        if values.ndim > 3:
            raise ValueError(f"{group}.{name}: a series has at most joints × entries per tick, got {values.shape[1:]}")
        if values.ndim == 3:
            node = {"type": "object", "properties": {VECTOR: {"type": "array", "items": node}}, "required": [VECTOR]}
        if values.ndim >= 2:
            node = {"type": "array", "items": node}
        properties[name] = {**node, "description": DESCRIPTIONS.get(name, "controller internal")}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": f"mrrsim.{group}",
        "description": f"mrrsim {group} of one control tick; joint arrays are indexed joint 1, 2, …; SI units",
        "type": "object",
        "properties": properties,
        "required": list(properties),
    }


def from_json(value: Any) -> Any:
    """A recorded value as a plain nested list: per-joint ``{values: [...]}`` objects unwrapped."""
    if isinstance(value, list) and value and isinstance(value[0], dict):
        return [item[VECTOR] for item in value]
    return value

"""The joint-space baselines' law: PID, PD with gravity and friction feedforward, computed torque and
sliding mode, one kernel (:func:`mrrsim.control.kernels.joint_tick`) with a code per law.

Each type's config and builder is its own module (:mod:`~mrrsim.control.pid`,
:mod:`~mrrsim.control.pd_model`, :mod:`~mrrsim.control.computed_torque`,
:mod:`~mrrsim.control.sliding_mode`); this module packs their shared workspace and holds the keys
the friction feedforward shares. The laws, per joint, e = q_d − q̂, ė = q̇_d − q̂̇ (4.9):

- PID: τ = Kp·e + Kd·ė + Ki·∫e dt, the integral held within |Ki·∫e dt| ≤ ``integral_limit`` (N·m),
  integrated by forward Euler over the control period (anti-windup by clamping);
- PD + model: τ = Kp·e + Kd·ė + g(q̂) + F_c·tanh(v/v₀) + b·v, each model term where asked;
- computed torque: τ = M(q̂)(q̈_d + Kd·ė + Kp·e) + c(q̂, q̂̇) + g(q̂) (+ the friction model), Kp and
  Kd in 1/s² and 1/s: on the exact model and the true state the error obeys ë + Kd·ė + Kp·e = 0;
- sliding mode on s = ė + λe with a boundary layer φ, sat(x) = max(−1, min(1, x)): model-free
  τ = Kp·e + Kd·ė + K·sat(s/φ) (K in N·m); through the model
  τ = M(q̂)(q̈_d + λė + K·sat(s/φ)) + c + g (+ friction) + Kp·e + Kd·ė (K in rad/s²), where on the
  exact model ṡ = −K·sat(s/φ) − M⁻¹(Kp·e + Kd·ė).

The friction term's velocity v is the reference's q̇_d by default (a feedforward: no noise, no lag,
its sign right whenever the robot tracks) or the rate estimate q̂̇ (``friction_velocity:
estimate``); tanh(v/v₀) smooths the Coulomb term's sign over |v| ≲ v₀ (``friction_smoothing_deg_s``).
"""

from __future__ import annotations

from typing import Any, Literal, Sequence

import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field

from mrrsim.control import kernels as ck
from mrrsim.control.model_terms import ModelBasedConfig
from mrrsim.control.registry import ControllerRow
from mrrsim.control.runner import KernelLaw
from mrrsim.control.schema import per_joint
from mrrsim.control.workspace import Member, Workspace, broadcast_rows

#: Each law's code and the parts it reports.
KINDS = {
    "pid": (ck.KIND_PID, ("u_pd", "u_i")),
    "pd_model": (ck.KIND_PD_MODEL, ("u_pd", "u_model")),
    "computed_torque": (ck.KIND_COMPUTED_TORQUE, ("u_pd", "u_model")),
    "sliding_mode": (ck.KIND_SLIDING_MODE, ("u_pd", "u_s", "s")),
}


class JointLaw(KernelLaw):
    """One of the joint-space baselines over rows of a batch (see the module); every parameter of
    shape (), (J,) or (rows, J), in SI units (N·m/rad, N·m·s/rad, N·m/(rad·s), N·m, 1/s, rad/s).

    Parameters
    ----------
    kind
        "pid", "pd_model", "computed_torque" or "sliding_mode".
    kp, kd
        The proportional and derivative gains (computed torque: 1/s² and 1/s).
    ki, integral_limit
        PID's integral gain and its term's bound, N·m.
    slope, switching, layer
        The sliding mode's λ (1/s), K and φ (rad/s).
    smoothing
        v₀ of the Coulomb term's tanh(v/v₀), rad/s.
    gravity, friction, friction_estimate, inertial
        Whether g(q̂) and the friction model are added, whether the friction's v is the estimate,
        whether the sliding mode acts through M(q̂).
    """

    def __init__(
        self,
        kind: str,
        kp: ArrayLike,
        kd: ArrayLike,
        *,
        ki: ArrayLike = 1.0,
        integral_limit: ArrayLike = 0.0,
        slope: ArrayLike = 1.0,
        switching: ArrayLike = 0.0,
        layer: ArrayLike = 1.0,
        smoothing: ArrayLike = 1.0,
        gravity: bool = False,
        friction: bool = False,
        friction_estimate: bool = False,
        inertial: bool = False,
    ) -> None:
        self.kind = kind
        self.params = {
            name: np.asarray(value, dtype=float)
            for name, value in dict(
                kp=kp, kd=kd, ki=ki, i_limit=integral_limit, slope=slope, switching=switching, layer=layer,
                smoothing=smoothing,
            ).items()
        }  # fmt: skip
        inertial = inertial or kind == "computed_torque"
        self.flags = {"gravity": gravity, "friction": friction, "estimate": friction_estimate, "inertial": inertial}
        terms = {"gravity"} if gravity else set()
        terms |= {"friction"} if friction else set()
        terms |= {"mass", "bias"} if inertial else set()
        self.model_terms = frozenset(terms)
        self.reads_state = bool(terms)
        self.workspace: Workspace | None = None

    def reset(self, batch: int, n_joints: int) -> None:
        shape = (n_joints,)
        values = {name: broadcast_rows(value, batch, shape) for name, value in self.params.items()}
        for name in ("integral", "u_pd", "u_i", "u_s", "u_model", "s"):
            values[name] = np.zeros((batch, n_joints))
        values["scratch"] = np.zeros(2 * n_joints)
        self.workspace = space = Workspace(ck.JOINT, values)
        code, parts = KINDS[self.kind]
        header = {"rows": batch, "joints": n_joints, "kind": code, **{k: int(v) for k, v in self.flags.items()}}
        layout = [header[flag] for flag in ck.JOINT_FLAGS]
        layout = np.array([*layout, *space.offsets, *range(batch)], dtype=np.int64)
        shown = parts + (("u_model",) if self.kind == "sliding_mode" and self.flags["inertial"] else ())
        member = Member(np.arange(batch), ck.joint_tick, space.data, layout, {k: space.view(k) for k in shown})
        member.needs = self.model_terms
        self._packed([member])


class FrictionFeedforward(ModelBasedConfig):
    """The keys of a controller that feeds the friction model forward."""

    friction_velocity: Literal["reference", "estimate"] = Field(
        "reference", description="the velocity that sets the friction term: the reference's q̇_d or the rate estimate"
    )
    friction_smoothing_deg_s: float = Field(
        1.0, gt=0, description="v₀ of the Coulomb term's tanh(v/v₀), which smooths its sign near v = 0, deg/s"
    )



def gains(rows: Sequence[ControllerRow], n_joints: int, key: str, where: str = "entry") -> np.ndarray:
    """Per-joint value ``key`` of every row, (rows, J): from the row's tuning (``where`` "tuning") or
    its entry.

    Parameters
    ----------
    rows
        The controller rows.
    n_joints
        J.
    key
        The key.
    where
        "tuning" or "entry".
    """
    if where == "tuning":
        return np.array([per_joint(getattr(t, key), n_joints, c.tuning_key(key)) for c, t in rows])
    return np.array([per_joint(getattr(c, key), n_joints, f"controllers[{c.name}].{key}") for c, _ in rows])


def pd_gains(rows: Sequence[ControllerRow], n_joints: int) -> tuple[np.ndarray, np.ndarray]:
    """The tuning block's Kp and Kd of every row, each (rows, J)."""
    return gains(rows, n_joints, "kp", "tuning"), gains(rows, n_joints, "kd", "tuning")


def friction_args(rows: Sequence[ControllerRow], n_joints: int) -> dict[str, Any]:
    """The law's friction arguments for rows of a :class:`FrictionFeedforward` type that stack (they
    share the velocity's source): v₀ per row and joint in rad/s, and whether v is the estimate."""
    smoothing = np.radians([[c.friction_smoothing_deg_s] * n_joints for c, _ in rows])
    return {"smoothing": smoothing, "friction_estimate": rows[0].config.friction_velocity == "estimate"}

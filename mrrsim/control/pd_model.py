"""PD with the robot's gravity and friction fed forward: ``pd_gravity`` and ``pd_friction`` (the law:
:mod:`mrrsim.control.baseline`; the model's terms from the loop: :mod:`mrrsim.control.model_terms`)."""

from __future__ import annotations

from typing import Any, ClassVar, Literal, Sequence

from pydantic import Field

from mrrsim.control.baseline import FrictionFeedforward, JointLaw, friction_args, pd_gains
from mrrsim.control.model_terms import ModelBasedConfig
from mrrsim.control.registry import ControllerRow, register_controller


class PDGravityController(ModelBasedConfig):
    """PD + g(q̂): the tuning block's Kp and Kd, and the controller's model's gravity at the measured angles."""

    type: Literal["pd_gravity"] = Field(description="the registered controller type")

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {"name": "PD+G", "type": "pd_gravity"}

    @property
    def model_terms(self) -> frozenset[str]:
        return frozenset({"gravity"})


class PDFrictionController(FrictionFeedforward):
    """PD + F_c·tanh(v/v₀) + b·v, with g(q̂) too if ``gravity``: the friction model of the controller's model."""

    type: Literal["pd_friction"] = Field(description="the registered controller type")
    gravity: bool = Field(False, description="also feed g(q̂) forward")

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {"name": "PD+F", "type": "pd_friction"}

    @property
    def model_terms(self) -> frozenset[str]:
        return frozenset({"friction", *(("gravity",) if self.gravity else ())})


def build_pd_gravity(rows: Sequence[ControllerRow], n_joints: int) -> JointLaw:
    """One PD + gravity law whose row b is ``rows[b]``."""
    return JointLaw("pd_model", *pd_gains(rows, n_joints), gravity=True)


def build_pd_friction(rows: Sequence[ControllerRow], n_joints: int) -> JointLaw:
    """One PD + friction law whose row b is ``rows[b]`` (rows that stack share gravity and the velocity's source)."""
    gravity = rows[0].config.gravity
    return JointLaw("pd_model", *pd_gains(rows, n_joints), gravity=gravity, friction=True, **friction_args(rows, n_joints))


register_controller("pd_gravity", PDGravityController, build_pd_gravity, stack_key=lambda row: ())
register_controller(
    "pd_friction",
    PDFrictionController,
    build_pd_friction,
    stack_key=lambda row: (row.config.gravity, row.config.friction_velocity),
)

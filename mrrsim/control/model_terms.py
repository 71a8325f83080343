"""The robot's model terms a law may ask for, and the controller's model as a config names it.

A law that needs the robot's dynamics names them in its ``model_terms``:

- ``gravity``: g(q̂), N·m (B, J);
- ``bias``: c(q̂, q̂̇) + g(q̂), the Coriolis, centrifugal and gravity torques, N·m (B, J);
- ``mass``: M(q̂), the joint-space inertia with the drives' armature, kg·m² (B, J, J);
- ``friction``: the friction model's Coulomb level F_c (N·m) and viscous coefficient b (N·m·s/rad)
  per joint (B, J, 2), constant over a run.

Inverse dynamics at an acceleration a is M(q̂)·a + c + g, which a kernel forms from ``mass`` and
``bias``. The terms are evaluated at the tick's estimate: q̂ the measured angles, q̂̇ the rate
estimate, never the plant's true state. The control layer knows nothing of MuJoCo: the loop's
layer computes them (:mod:`mrrsim.sim.model_terms`, with MuJoCo's own functions) and writes them
into the controller's floats (:data:`~mrrsim.control.kernels.TRACK`) before the law's kernel runs;
a law called on its own gets them in its :class:`~mrrsim.control.laws.JointState`.

The controller's model is the plant's own unless ``model:`` says otherwise. That is the best case:
a real controller's model is never exact, which is what ``model.scale`` (or another robot) is for.
"""

from __future__ import annotations

from typing import Any

from pydantic import Field

from mrrsim.control.schema import ControllerConfig, Strict

TERMS = ("gravity", "bias", "mass", "friction")
"""Every model term a law may ask for, in the order of :class:`~mrrsim.control.laws.JointState`'s fields."""


class ModelScale(Strict):
    """Factors on the controller's model, each 1 for the model as it is."""

    mass: float = Field(1.0, gt=0, description="every body's mass and inertia ×")
    armature: float = Field(1.0, ge=0, description="every joint's armature and its motor rotor's inertia ×")
    friction: float = Field(1.0, ge=0, description="every joint's Coulomb friction level ×")
    damping: float = Field(1.0, ge=0, description="every joint's viscous damping ×")


class ControllerModel(Strict):
    """The robot model a model-based controller holds: a robot (the plant's own by default) with factors."""

    robot: str | dict[str, Any] | None = Field(
        None,
        description="a standard robot's name or a robot file (module YAML, MJCF, URDF; an identified robot's "
        "YAML), relative to the config; None: the plant the run simulates, as it starts (the best case)",
    )
    scale: ModelScale = Field(default_factory=ModelScale, description="factors on that robot's parameters")


class ModelBasedConfig(ControllerConfig):
    """The base of a controller entry whose law needs model terms: its ``model``."""

    model: ControllerModel = Field(
        default_factory=ControllerModel, description="the robot model the controller holds (default: the plant's own)"
    )

    @property
    def model_terms(self) -> frozenset[str]:
        """The model terms this entry's law needs (:data:`TERMS`); each type says which."""
        return frozenset()


def needs_of(config: Any) -> frozenset[str]:
    """The model terms a controller entry's law needs: its ``model_terms``, or none.

    Parameters
    ----------
    config
        A controller entry.
    """
    return frozenset(getattr(config, "model_terms", frozenset()))

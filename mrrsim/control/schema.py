"""What every controller config shares: the strict pydantic base, per-joint values, the shared
``tuning`` block, and the base of a controller entry with its own overrides of that block.

Sec. 4.4.1's comparison rule (the same Kp, Kd, m, n and F for every controller) is the
default: the ``tuning`` block holds it and every controller reads it. A controller entry may
set any key of the block for itself under its own ``tuning:``, which is what a tuner needs.
"""

from __future__ import annotations

import copy
from typing import Any, ClassVar, NamedTuple, Union

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, create_model, model_validator

PerJoint = Union[float, list[float]]
"""A config value given once for all joints (a number) or once per joint (a list, in control
order): the type of ``tuning.kp`` and of a plugin's per-joint keys; :func:`per_joint` reads it."""


class Strict(BaseModel):
    """Config models: unknown keys are errors, values are frozen and finite."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True, populate_by_name=True
    )


def per_joint(value: PerJoint, n_joints: int, key: str) -> np.ndarray:
    """A config value given once for all joints or once per joint, as an (n_joints,) array.

    Parameters
    ----------
    value
        The value, in the key's unit: a number for all joints, or a list of ``n_joints``.
    n_joints
        J, the robot's controlled joints.
    key
        The key's name, for the error when a list has another length.
    """
    array = (
        np.broadcast_to(np.asarray(value, dtype=float), (n_joints,))
        if np.ndim(value) == 0
        else np.asarray(value, dtype=float)
    )
    if array.shape != (n_joints,):
        raise ValueError(f"{key} has {np.size(value)} values for a robot with {n_joints} joints")
    return array.copy()


class TuningConfig(Strict):
    """The gains every controller shares (Sec. 4.4.1), unless a controller sets its own."""

    kp: PerJoint = Field(description="PD proportional gain, N·m/rad")
    kd: PerJoint = Field(description="PD derivative gain, N·m·s/rad")
    m: float = Field(0.5, description="weight of the lower term in (4.7); T1 uses k = m + n")
    n: float = Field(0.5, description="weight of the upper term in (4.7)")
    fuzzy_gain: PerJoint = Field(description="K_u: N·m per unit of fuzzy output")
    e_range_deg: PerJoint = Field(description="|e| that maps to e_n = 1, deg")
    e_dot_range_deg_s: PerJoint = Field(description="|ė| that maps to ė_n = 1, deg/s")
    adaptation_gain: float | list[float] = Field(
        10.0, description="F of (4.50): a scalar (F = f·I) or 18 diagonal entries"
    )
    fou_half_width: float = Field(
        0.2,
        gt=0,
        lt=0.5,
        description="IT2 sets' footprint: every foot blurred by ± this, on the normalised universe "
        "(for the default sets; a controller's own membership replaces them)",
    )


def _optional_fields(model: type[BaseModel]) -> dict[str, Any]:
    """Every field of ``model``, optional (default None), its bounds and description kept."""
    out = {}
    for name, field in model.model_fields.items():
        optional = copy.copy(field)
        optional.default, optional.default_factory = None, None
        out[name] = (field.annotation | None, optional)
    return out


TuningOverride = create_model(
    "TuningOverride",
    __base__=Strict,
    __doc__="Keys of the shared tuning block that one controller sets for itself; the others it takes from the block.",
    **_optional_fields(TuningConfig),
)


class Sensing(NamedTuple):
    """What a run's measurements are made of: angle noise std and encoder resolution (rad; None:
    no quantization), and the rate estimator at the control period
    (:class:`~mrrsim.control.rate.RateFilter`)."""

    noise_std: float
    resolution: float | None
    rate: Any


class ControllerConfig(Strict):
    """The base of every controller entry: a label, the registered ``type``, and overrides of the tuning block.

    A controller type subclasses this with ``type: Literal["its_name"]`` and its own keys, says
    in ``tuning_keys`` which keys of the tuning block its law reads (overriding any other is an
    error), and gives in ``example`` an entry that the registry's contract tests run."""

    name: str = Field(min_length=1, description="label in tables, e.g. 'IT2 fixed'")
    type: str = Field(description="registered controller type (mrrsim.control.CONTROLLERS)")
    tuning: TuningOverride | None = Field(  # type: ignore[valid-type]
        None, description="this controller's own values for keys of the shared tuning block"
    )

    tuning_keys: ClassVar[frozenset[str]] = frozenset(TuningConfig.model_fields)
    example: ClassVar[dict[str, Any] | None] = None

    @model_validator(mode="after")
    def _overrides_used(self) -> ControllerConfig:
        if self.tuning is not None:
            unused = sorted(k for k, v in self.tuning if v is not None and k not in self.tuning_keys)
            if unused:
                raise ValueError(
                    f"tuning.{unused[0]}: a {self.type} controller does not use it "
                    f"(it reads {sorted(self.tuning_keys) or 'no tuning keys'})"
                )
        return self

    def tuned(self, shared: TuningConfig) -> TuningConfig:
        """The tuning this controller runs with: the shared block with its own overrides."""
        if self.tuning is None:
            return shared
        own = {k: v for k, v in self.tuning if v is not None}
        return TuningConfig.model_validate({**shared.model_dump(), **own})

    def sensed(self, sensing: Sensing, tuning: TuningConfig, n_joints: int) -> ControllerConfig:
        """This entry with whatever it sizes from its run's sensing filled in (a dead zone's width,
        say); the default: itself."""
        return self

    def tuning_key(self, key: str) -> str:
        """Where the value of tuning ``key`` came from, for error messages."""
        if self.tuning is not None and getattr(self.tuning, key) is not None:
            return f"controllers[{self.name}].tuning.{key}"
        return f"tuning.{key}"

    @property
    def effort_group(self) -> str | None:
        """Which effort figure the controller joins ("T1", "IT2"), or None."""
        return None

    @property
    def adapts(self) -> bool:
        """Whether its parameters (Θ) adapt online, so that a Θ(t) figure is drawn."""
        return False

    @property
    def compensated(self) -> bool:
        """Whether its law adds the compensator u_e (its ``compensator`` entry), so that u_e is plotted."""
        return False

    @property
    def theta0(self) -> np.ndarray | None:
        """Θ₀, where the adapted parameters ``theta`` start (per joint), for their drift |Θ − Θ₀|;
        None: nothing adapts."""
        return None

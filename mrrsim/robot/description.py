"""A robot described as data: which modules, in which order, mounted how.

A description lists module instances. Each one attaches to its ``parent``'s output interface
(the previous module by default; the world for the first), optionally offset and rotated by its
``mount``. Its ``params`` override the module file's values. Everything is validated before a
model is built, and errors name the field (``modules.3.joint.params.gear_ratio``).
"""

from __future__ import annotations

import functools
from typing import Annotated, Any, Literal

import mujoco
import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, SerializeAsAny, create_model, model_validator

from mrrsim.robot.modules import MODULES, ModuleKind

_NAME = r"^[A-Za-z][A-Za-z0-9_]*$"
_ORTHONORMAL_TOL = 1e-6


class Mount(BaseModel):
    """Pose of a module's input interface in its parent's output-interface frame."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True)

    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Translation, m."""
    euler_deg: tuple[float, float, float] | None = None
    """Rotations about x, then the new y, then the new z (MuJoCo's intrinsic ``xyz``), degrees."""
    rotation: tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]] | None = None
    """A 3×3 rotation matrix (rows), which must be orthonormal with determinant +1."""

    @model_validator(mode="after")
    def _check(self) -> Mount:
        if self.euler_deg is not None and self.rotation is not None:
            raise ValueError("give either euler_deg or rotation, not both")
        if self.rotation is not None:
            r = np.array(self.rotation)
            err = np.abs(r.T @ r - np.eye(3)).max()
            if err > _ORTHONORMAL_TOL or np.linalg.det(r) < 0:
                raise ValueError(
                    f"rotation must be orthonormal with determinant +1 (|RᵀR - I| <= {_ORTHONORMAL_TOL}); "
                    f"got |RᵀR - I| = {err:.3g}, det = {np.linalg.det(r):.6g}"
                )
        return self

    def matrix(self) -> np.ndarray:
        """The 3×3 rotation."""
        if self.rotation is not None:
            return np.array(self.rotation, dtype=float)
        if self.euler_deg is None:
            return np.eye(3)
        out = np.eye(3)
        for axis, angle in zip(np.eye(3), np.radians(self.euler_deg)):
            q = np.zeros(4)
            mujoco.mju_axisAngle2Quat(q, axis, angle)
            r = np.zeros(9)
            mujoco.mju_quat2Mat(r, q)
            out = out @ r.reshape(3, 3)
        return out

    def quaternion(self) -> np.ndarray:
        """The rotation as a unit quaternion (w, x, y, z)."""
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, self.matrix().ravel())
        return q


class _ModuleSpec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True)

    name: str = Field(pattern=_NAME)
    """Instance name, unique in the robot (``joint2``)."""
    mount: Mount = Mount()
    parent: str | None = None
    """Instance to attach to: the previous module if omitted, ``world`` for the ground."""

    @property
    def kind(self) -> ModuleKind:
        return MODULES[self.module]  # type: ignore[attr-defined]


@functools.cache
def module_spec_model(kind: ModuleKind) -> type[_ModuleSpec]:
    """The model of a module instance of ``kind``: its ``module`` name and its ``params``."""
    return create_model(
        f"{kind.name.capitalize()}Module",
        __base__=_ModuleSpec,
        module=(Literal[kind.name], ...),  # type: ignore[valid-type]
        params=(kind.params, kind.params()),
    )


def _validate_spec(value: Any) -> _ModuleSpec:
    """A module entry validated with the model of the kind its ``module`` names, looked up when the
    entry is validated (so a kind a plugin registers is known)."""
    if isinstance(value, _ModuleSpec):
        return value
    if not isinstance(value, dict) or "module" not in value:
        raise ValueError(f"a module entry needs a 'module', one of: {MODULES.listing()}")
    return module_spec_model(MODULES.resolve(value["module"])).model_validate(value)


ModuleSpec = Annotated[SerializeAsAny[_ModuleSpec], BeforeValidator(_validate_spec)]
"""A module instance: the model its ``module`` kind names validates it."""


class RobotDescription(BaseModel):
    """A robot assembled from modules.

    It also takes the plant-parameter keys that every robot shares (:mod:`mrrsim.robot.drive`):
    ``joints.<joint module>.<key>`` and ``payload.mass``, folded into the modules' ``params`` as
    the description is read, so that ``robots.*.joints.joint1.friction`` and
    ``robots.*.modules.joint1.params.friction`` are the same setting (the first wins if both are given).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True)

    name: str = Field(pattern=_NAME)
    """Names the robot in tables, recordings and its MJCF model."""
    modules: list[ModuleSpec] = Field(min_length=1)
    """The modules from the base outwards; each attaches to the one before unless its ``parent`` names another."""
    timestep: float = Field(0.001, gt=0, le=0.1)
    """Default physics step written into the MJCF, s (an experiment can choose its own)."""

    @model_validator(mode="before")
    @classmethod
    def _plant_keys(cls, data: Any) -> Any:
        if not isinstance(data, dict) or not {"joints", "payload"} & data.keys():
            return data
        data = dict(data)
        modules = [dict(m) if isinstance(m, dict) else m for m in data.get("modules") or []]
        by_name = {m.get("name"): m for m in modules if isinstance(m, dict)}
        joints = data.pop("joints", None) or {}
        if isinstance(joints, list):
            joints = {j.get("name"): {k: v for k, v in j.items() if k != "name"} for j in joints if isinstance(j, dict)}
        if not isinstance(joints, dict):
            raise ValueError("joints: expected a mapping of joint module name to its keys")
        for name, values in joints.items():
            module = by_name.get(name)
            if module is None or module.get("module") != "joint":
                known = [m.get("name") for m in modules if isinstance(m, dict) and m.get("module") == "joint"]
                raise ValueError(f"joints.{name}: the robot has no joint module named {name!r} (its joint modules: {known})")
            if not isinstance(values, dict):
                raise ValueError(f"joints.{name}: expected a mapping of keys such as friction")
            module["params"] = {**(module.get("params") or {}), **values}
        payload = data.pop("payload", None)
        if payload is not None:
            found = [m for m in modules if isinstance(m, dict) and m.get("module") == "payload"]
            if not found or not isinstance(payload, dict):
                raise ValueError("payload: expected {mass: kg}, on a robot with a payload module")
            found[0]["params"] = {**(found[0].get("params") or {}), **payload}
        data["modules"] = modules
        return data

    @model_validator(mode="after")
    def _check_tree(self) -> RobotDescription:
        seen: dict[str, ModuleKind] = {}
        for i, spec in enumerate(self.modules):
            if spec.name in seen or spec.name == "world":
                raise ValueError(f"modules.{i}.name: {spec.name!r} is used twice (or is 'world')")
            parent = self.parent_of(i)
            if parent != "world":
                if parent not in seen:
                    raise ValueError(f"modules.{i}.parent: {parent!r} is not a module listed before {spec.name!r}")
                if not seen[parent].has_output:
                    raise ValueError(
                        f"modules.{i}.parent: {parent!r} is a {seen[parent].name}, which has no output interface"
                    )
            seen[spec.name] = spec.kind
        return self

    def parent_of(self, index: int) -> str:
        """The instance that module ``index`` attaches to, or ``"world"``."""
        spec = self.modules[index]
        if spec.parent is not None:
            return spec.parent
        return "world" if index == 0 else self.modules[index - 1].name

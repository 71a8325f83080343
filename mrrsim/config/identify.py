"""Identification configs: which robot, which of its plant parameters within which bounds, fitted to
which recordings (``mrrsim identify CONFIG``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

from pydantic import Field, model_validator

from mrrsim.control.schema import Strict as _Strict
from mrrsim.config.kinds import load_config
from mrrsim.config.loading import read_yaml
from mrrsim.config.overrides import apply_override
from mrrsim.config.plugins import Pluggable, read_plugins
from mrrsim.config.robot import RobotEntry, read_robot_entry


class FittedParameter(_Strict):
    """One plant parameter to fit, by its key relative to the robot, and its box bounds."""

    key: str = Field(
        min_length=1,
        description="joints.<joint>.<friction|damping|armature|rotor_inertia|gear_ratio> (<joint> may be *: "
        "every controlled joint) or payload.mass; the robots.*. keys of sweeps and tuning, without robots.*.",
    )
    low: float = Field(ge=0, description="lower bound, in the key's unit")
    high: float = Field(description="upper bound, in the key's unit")

    @model_validator(mode="after")
    def _bounds(self) -> FittedParameter:
        if not self.low < self.high:
            raise ValueError(f"{self.key}: empty bounds, low {self.low:g} must be < high {self.high:g}")
        return self


class Recording(_Strict):
    """A log to fit: an mrrsim MCAP or Parquet recording, a CSV, or a ROS 2 bag (MCAP)."""

    path: str = Field(
        min_length=1,
        description="the file, relative to this config; a glob (logs/*-excite/arm2__pd.parquet) takes its last "
        "match in sorted order, the newest run",
    )
    topic: str | None = Field(None, description="ROS 2 bags: the JointState topic (default: every JointState message)")


class IdentifyConfig(Pluggable):
    """Fit a robot's plant parameters to recorded joint data (mujoco.sysid, open-loop replay)."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", description="names the output directory")
    robot: RobotEntry = Field(description="the robot, as an entry of an experiment's robots: (name, path, inline)")
    parameters: list[FittedParameter] = Field(min_length=1, description="what to fit, within which bounds")
    recordings: list[Recording] = Field(min_length=1, description="the logs to fit")
    physics_dt: float = Field(
        0.001, gt=0, le=0.01, description="physics step of the replay, s (for mrrsim's recordings: their sim.physics_dt)"
    )
    alpha: float = Field(0.05, gt=0, lt=1, description="confidence intervals at 1 - alpha")
    max_iters: int = Field(100, ge=1, description="most iterations of the least-squares solver")


def read_identify(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[Any, str]:
    """The identification document at ``path``, its plugins (and the ``--plugin`` names ``plugins``)
    loaded, its robot's files read in (relative to it), with ``--set`` overrides: the identify
    kind's ``read``.

    Parameters
    ----------
    path
        The identification config (YAML).
    overrides
        ``--set`` assignments, ``key=value``.
    plugins
        ``--plugin`` names loaded first.
    """
    directory = Path(path).resolve().parent
    data = read_plugins(read_yaml(path), directory, str(path), plugins)
    for assignment in overrides:
        data = apply_override(data, assignment)
    if isinstance(data, dict) and "robot" in data:
        data["robot"] = read_robot_entry(data["robot"], directory, f"{path}: robot")
    return data, str(path) + (" (with --set " + ", ".join(overrides) + ")" if overrides else "")


def load_identify(path: str | Path, plugins: Sequence[str] = (), overrides: Sequence[str] = ()) -> IdentifyConfig:
    """The identification config at ``path``, its plugins (and the ``--plugin`` names ``plugins``)
    loaded, its robot's files read in (relative to it), with ``--set`` ``overrides``, validated.

    Parameters
    ----------
    path
        The identification config (YAML).
    plugins
        ``--plugin`` names loaded first.
    overrides
        ``--set`` assignments, ``key=value``.
    """
    return load_config("identify", path, overrides, plugins)

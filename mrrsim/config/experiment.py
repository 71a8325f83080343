"""The experiment config: robots × controllers, run under one loop, sensor and reference.

Fields that take degrees say so in their names (``amplitude_deg``); everything else is SI.
The controllers share one ``tuning`` block, which is Sec. 4.4.1's comparison rule made
structural: the same Kp and Kd for all, the same m and n for T1 and IT2 (k = m + n for T1),
one F. A controller may set any key of the block for itself (its own ``tuning:``), which the
paper suite does not. The controller entries are the registered types of
:mod:`mrrsim.control.registry`, each validated with its own model.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import (
    BeforeValidator,
    Field,
    SerializeAsAny,
    StringConstraints,
    ValidationInfo,
    field_validator,
    model_validator,
)

from mrrsim.config.plugins import Pluggable
from mrrsim.config.robot import RobotEntry
from mrrsim.control.rate import DifferenceRate, validate_rate
from mrrsim.control.registry import validate_controller
from mrrsim.control.schema import ControllerConfig, PerJoint, TuningConfig
from mrrsim.control.schema import Strict as _Strict


#: The most physics steps one run may take: 11.6 simulated days at the default 1 ms. The loop's
#: memory does not grow with a run's length (its metrics stream, its kept trace is decimated),
#: so the cap only keeps a typo such as ``sim.duration=1e308`` from meaning "run for ever".
MAX_PHYSICS_STEPS = 10**9


def substeps_per_period(control_period: float, physics_dt: float) -> int:
    """Physics steps per control period; an error unless the period is a whole multiple of the step."""
    if not (physics_dt > 0 and control_period > 0):
        raise ValueError("physics_dt and control_period must be > 0")
    ratio = control_period / physics_dt
    if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
        raise ValueError(f"control_period {control_period} s is not a whole multiple of physics_dt {physics_dt} s")
    return int(round(ratio))


class SimConfig(_Strict):
    """Timing of the loop and the safety limits that stop a run: the loop's own settings (mrrsim.sim)."""

    physics_dt: float = Field(0.001, gt=0, le=0.01, description="physics timestep, s")
    control_period: float = Field(
        0.01,
        gt=0,
        le=1.0,
        description="control period, s; a whole multiple of physics_dt. Default 100 Hz: the thesis's CAN-bus and "
        "RS-232 loop allowed 'only a low control frequency' (Sec. 4.4.1)",
    )
    duration: float = Field(
        60.0, gt=0, description="simulated time per run, s; at most MAX_PHYSICS_STEPS (10⁹) physics steps"
    )
    delay_ticks: int = Field(0, ge=0, le=100, description="actuation delay, whole control ticks")
    q_limit_deg: float | None = Field(175.0, gt=0, description="a run stops if any |q| exceeds this, deg")
    qd_limit_deg_s: float | None = Field(720.0, gt=0, description="a run stops if any |q̇| exceeds this, deg/s")
    threads: int = Field(0, ge=0, description="physics threads for mujoco.batch; 0: all CPUs")

    @model_validator(mode="before")
    @classmethod
    def _removed(cls, data: Any) -> Any:
        if isinstance(data, dict) and "kernels" in data:
            raise ValueError(
                "sim.kernels was removed: every control law now runs as its one compiled kernel (the NumPy laws it "
                "chose are the tests' oracle), so there is no path to choose; delete the key (and MRRSIM_KERNELS)"
            )
        return data

    @field_validator("duration")
    @classmethod
    def _capped(cls, duration: float, info: ValidationInfo) -> float:
        physics_dt = info.data.get("physics_dt")
        if physics_dt is not None and duration / physics_dt > MAX_PHYSICS_STEPS:
            raise ValueError(
                f"{duration:g} s is {duration / physics_dt:.3g} physics steps of {physics_dt:g} s; a run may take at "
                f"most {MAX_PHYSICS_STEPS:.0e} ({MAX_PHYSICS_STEPS * physics_dt:g} s at this physics_dt)"
            )
        return duration

    @model_validator(mode="after")
    def _period_multiple(self) -> SimConfig:
        substeps_per_period(self.control_period, self.physics_dt)
        return self

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return substeps_per_period(self.control_period, self.physics_dt)

    @property
    def n_ticks(self) -> int:
        """Control ticks in ``duration``."""
        return int(math.floor(self.duration / self.control_period + 1e-9))

    @property
    def q_limit(self) -> float | None:
        """|q| above which a run stops, rad."""
        return None if self.q_limit_deg is None else math.radians(self.q_limit_deg)

    @property
    def qd_limit(self) -> float | None:
        """|q̇| above which a run stops, rad/s."""
        return None if self.qd_limit_deg_s is None else math.radians(self.qd_limit_deg_s)


class SensorConfig(_Strict):
    """The encoder and the rate estimate the controllers see."""

    encoder_counts_per_rev: float | None = Field(
        409600, gt=0, description="counts per output revolution (1024 lines × 4 × 100:1); null: no quantization"
    )
    noise_std_deg: float = Field(0.0, ge=0, description="Gaussian noise on the measured angle, deg")
    rate: Annotated[SerializeAsAny[_Strict], BeforeValidator(validate_rate)] = Field(
        default_factory=DifferenceRate,
        description="the rate estimator, by kind (mrrsim.control.RATE_ESTIMATORS): difference; lowpass with "
        "cutoff_hz; kalman with model and process_std; observer with disturbance and process_std "
        "(configs/paper.yaml: the thesis's difference; configs/paper_handtuned.yaml, for long noisy runs: the observer with "
        "its disturbance state)",
    )

    @model_validator(mode="before")
    @classmethod
    def _replaced_keys(cls, data: Any) -> Any:
        if isinstance(data, dict) and "rate_filter_hz" in data:
            cutoff = data["rate_filter_hz"]
            new = "{kind: difference}" if cutoff is None else f"{{kind: lowpass, cutoff_hz: {cutoff}}}"
            raise ValueError(f"rate_filter_hz is replaced by sensor.rate: write rate: {new}")
        return data

    def resolution(self) -> float | None:
        """The encoder's count Δ, rad; None: no quantization."""
        counts = self.encoder_counts_per_rev
        return None if counts is None else 2 * math.pi / counts

    def measurement_std(self) -> float:
        """The std of the measured angle's error, rad: the noise and the quantisation step Δ/√12."""
        step = self.resolution() or 0.0
        return math.sqrt(math.radians(self.noise_std_deg) ** 2 + step**2 / 12)


class SineReference(_Strict):
    """q_d = A sin(2πft) on every joint, (4.51)."""

    kind: Literal["sine"] = "sine"
    amplitude_deg: float = Field(90.0, description="A, deg")
    frequency_hz: float = Field(0.05, gt=0, description="f, Hz")


class SineComponent(_Strict):
    amplitude_deg: PerJoint
    frequency_hz: PerJoint
    phase_deg: PerJoint = 0.0


class MultiSineReference(_Strict):
    """q_d = offset + Σ Aₖ sin(2πfₖt + φₖ) per joint."""

    kind: Literal["multisine"]
    components: list[SineComponent] = Field(min_length=1)
    offset_deg: PerJoint = 0.0


class PointToPointReference(_Strict):
    """A minimum-jerk move from start to goal."""

    kind: Literal["point_to_point"]
    start_deg: PerJoint
    goal_deg: PerJoint
    move_duration: float = Field(gt=0, description="s")
    start_time: float = Field(0.0, ge=0, description="s")


Reference = Annotated[Union[SineReference, MultiSineReference, PointToPointReference], Field(discriminator="kind")]


class DisturbanceConfig(_Strict):
    """A disturbance torque τ_d (4.8) on one joint."""

    kind: Literal["step", "sine", "noise"]
    joint: int = Field(ge=1, description="joint number, from 1")
    magnitude: float = Field(description="N·m (step size, sine amplitude, or noise standard deviation)")
    start: float = Field(0.0, ge=0, description="s")
    frequency_hz: float = Field(0.0, ge=0, description="for sine, Hz")

    def torque(self, t: float, rng: np.random.Generator) -> float:
        """τ_d at time t, N·m joint side, held over the control period: ``step`` is ``magnitude``
        from ``start`` on, ``sine`` ``magnitude``·sin(2π f t), ``noise`` a Gaussian of standard
        deviation ``magnitude`` drawn from the run's seeded generator each tick."""
        if t < self.start:
            return 0.0
        if self.kind == "step":
            return self.magnitude
        if self.kind == "sine":
            return self.magnitude * np.sin(2 * np.pi * self.frequency_hz * t)
        return float(rng.normal(0.0, self.magnitude))


class PayloadChangeConfig(_Strict):
    """At ``time`` the payload becomes ``mass`` kg (its shape, and so its inertia per kg, kept)."""

    time: float = Field(ge=0, description="s")
    mass: float = Field(ge=0, description="new payload mass, kg")


Controller = Annotated[SerializeAsAny[ControllerConfig], BeforeValidator(validate_controller)]
"""A controller entry: the model its ``type`` names in the registry validates it."""


class WindowConfig(_Strict):
    """The evaluation window of the metrics, and the intervals of their drift curves."""

    start: float = Field(0.0, ge=0, description="s")
    end: float | None = Field(None, gt=0, description="s; null: to the end of the run")
    interval: float = Field(
        60.0,
        gt=0,
        description="the metrics are also given per interval [0, I), [I, 2I), … of this length (drift curves), s",
    )


class RecordConfig(_Strict):
    """What ``mrrsim run`` records of every run, besides results.json and the tables (``--no-record``: nothing)."""

    sinks: list[Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_]*$")]] = Field(
        default_factory=lambda: ["mcap", "rerun"],
        description="one file per run for each: mcap (every channel and the robot, for Foxglove; mrrsim plot reads "
        "it), rerun (.rrd, for Rerun), parquet (the trace as a table), or a registered sink",
    )
    pose_decimation: int = Field(
        1, ge=1, description="link poses every this many control ticks (MCAP FrameTransforms, Rerun's 3D robot)"
    )
    block_ticks: int = Field(
        3000,
        ge=1,
        description="control ticks handed to the recorders at a time, each flushed to disk, and results.json "
        "checkpointed after each (Ctrl-C loses none; a killed process at most the last block)",
    )
    extra_figure_formats: list[Literal["svg", "pdf"]] = Field(
        default_factory=list,
        description="vector formats written beside every PNG figure (the same figure, same name), e.g. [svg, pdf]",
    )
    trace_points: int = Field(
        6000,
        ge=2,
        description="ticks per run kept in memory for the figures: a longer run keeps every k-th tick (the metrics and "
        "recordings see every tick)",
    )

    @field_validator("sinks")
    @classmethod
    def _unique(cls, sinks: list[str]) -> list[str]:
        if len(set(sinks)) != len(sinks):
            raise ValueError(f"each sink at most once, got {sinks}")
        return sinks


class ExperimentConfig(Pluggable):
    """An experiment suite: every robot × every controller."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", description="names the run directory")
    robots: list[RobotEntry] = Field(
        min_length=1,
        description="standard robot names (configs/robots/), paths (robot YAML, MJCF .xml, URDF .urdf; relative to "
        "the config, read in at load) or inline descriptions (modules: or file:)",
    )
    sim: SimConfig = Field(SimConfig(), description="loop timing and safety limits")
    sensor: SensorConfig = Field(SensorConfig(), description="encoder and rate estimate")
    reference: Reference = Field(
        SineReference(), description="reference trajectory on every joint (kind: sine, multisine, point_to_point)"
    )
    disturbances: list[DisturbanceConfig] = Field(default_factory=list, description="disturbance torques τ_d")
    payload_changes: list[PayloadChangeConfig] = Field(default_factory=list, description="scheduled payload masses")
    tuning: TuningConfig = Field(description="gains shared by every controller (a controller may set its own)")
    controllers: list[Controller] = Field(
        min_length=1,
        description="the controllers compared (type: pd, fuzzy_fixed, fuzzy_varying, custom, or registered)",
    )
    baseline: str = Field("PD", description="controller whose MSE PIm is measured against")
    window: WindowConfig = Field(WindowConfig(), description="evaluation window of the metrics")
    seed: int = Field(0, ge=0, description="seeds every random draw (noise, noisy disturbances)")
    record: RecordConfig = Field(RecordConfig(), description="recordings of every run: MCAP, Rerun")

    @model_validator(mode="after")
    def _check(self) -> ExperimentConfig:
        names = [c.name for c in self.controllers]
        if len(set(names)) != len(names):
            raise ValueError(f"controller names must be unique, got {names}")
        robots = [r if isinstance(r, str) else r.name for r in self.robots]
        if len(set(robots)) != len(robots):  # they name the tables' sections and the recordings
            raise ValueError(f"robot names must be unique, got {robots}")
        if self.baseline not in names:
            raise ValueError(f"baseline {self.baseline!r} is not one of the controllers {names}")
        if self.window.end is not None and self.window.end <= self.window.start:
            raise ValueError("window.end must be after window.start")
        nyquist = 0.5 / self.sim.control_period
        cutoff = getattr(self.sensor.rate, "cutoff_hz", None)
        if cutoff is not None and cutoff >= nyquist:
            raise ValueError(
                f"sensor.rate.cutoff_hz = {cutoff:g} Hz is not below the control loop's Nyquist "
                f"frequency, {nyquist:g} Hz at sim.control_period = {self.sim.control_period:g} s"
            )
        return self

"""Tuning configs (``configs/tune/*.yaml``): which controllers of a base experiment to tune over
which keys, the objective and effort constraint, the budget and sampler, and the training and
held-out conditions."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, ClassVar, Literal

from pydantic import Field, model_validator

from mrrsim.control.model_terms import ModelScale
from mrrsim.control.schema import Strict as _Strict
from mrrsim.config.overrides import select
from mrrsim.config.plugins import Pluggable

#: Keys a condition may not set: a condition is the robot's world (plant, sensing, reference,
#: loop, seed), never the controllers under comparison.
CONTROLLER_KEYS = ("controllers", "tuning", "baseline", "name")

#: The largest bound magnitude a space takes: a sample's square (an energy, a plot's log margin)
#: must stay a finite float, which 1e308 does not.
MAX_BOUND = 1e150


class Coupled(_Strict):
    """A key set from a parameter's value: ``factor`` × value, × the value of experiment key ``per``
    where given (e.g. Kd = 2.6·Kp·T with ``per: sim.control_period``)."""

    key: str = Field(min_length=1, description="dotted key, of the controller entry or the experiment (see scope)")
    scope: Literal["controller", "experiment"] = "controller"
    factor: float = Field(1.0, description="multiplies the parameter's value")
    per: str | None = Field(None, description="an experiment key whose value (as the candidate runs) also multiplies")


class Parameter(_Strict):
    """One tuned number: a dotted key of the controller's own entry (or of the experiment, with
    ``scope: experiment``), and its bounds or its values."""

    key: str = Field(
        min_length=1,
        description="dotted key of the controller entry, e.g. tuning.kp.1, lambda.0, robust.0.sigma, "
        "consequents.a1.4 (a tuning key reads the shared block's value, a value given once for all joints is "
        "spread over the joints when the key indexes one); with scope: experiment, a key of the experiment, e.g. "
        "robots.*.joints.joint1.friction, sim.control_period, sim.delay_ticks",
    )
    scope: Literal["controller", "experiment"] = Field(
        "controller", description="whose key: the tuned controller's entry, or the experiment (its plant, loop, sensor)"
    )
    low: float | None = Field(None, description="lower bound")
    high: float | None = Field(None, description="upper bound")
    scale: Literal["linear", "log"] = Field("linear", description="log: searched in log(value); needs low > 0")
    integer: bool = Field(False, description="whole numbers low … high (e.g. a delay in ticks)")
    values: list[float] | None = Field(
        None, min_length=2, description="instead of bounds: the few values it may take (e.g. control periods)"
    )
    start: float | None = Field(
        None, description="where the study starts; default the entry's value (a controller key), else the "
        "experiment's value, else the middle of the bounds (geometric on a log scale) or the first value"
    )
    coupled: list[Coupled] = Field(default_factory=list, description="keys set from this parameter's value")

    @model_validator(mode="after")
    def _bounds(self) -> Parameter:
        if self.values is not None:
            if self.low is not None or self.high is not None or self.integer or self.scale != "linear":
                raise ValueError(f"{self.key}: give values, or low and high (with scale, integer), not both")
            if len(set(self.values)) != len(self.values):
                raise ValueError(f"{self.key}: values repeat: {self.values}")
            self._representable(self.values)
            return self
        if self.low is None or self.high is None:
            raise ValueError(f"{self.key}: give low and high, or values")
        self._representable([self.low, self.high])
        if not self.low < self.high:
            raise ValueError(f"{self.key}: empty bounds, low {self.low:g} must be < high {self.high:g}")
        if self.scale == "log" and self.low <= 0:
            raise ValueError(f"{self.key}: a log scale needs low > 0, got [{self.low:g}, {self.high:g}]")
        if self.integer and (self.scale == "log" or not (self.low.is_integer() and self.high.is_integer())):
            raise ValueError(f"{self.key}: integer bounds must be whole numbers on a linear scale")
        return self

    def _representable(self, numbers: list[float]) -> None:
        for number in numbers:
            if not abs(number) <= MAX_BOUND:  # also NaN
                raise ValueError(
                    f"{self.key}: bound {number:g} cannot be searched: samples and their squares must be finite "
                    f"floats, so a bound's magnitude is at most {MAX_BOUND:g}"
                )

    @property
    def continuous(self) -> bool:
        """Searched over a range of floats (not whole numbers, not a list)."""
        return self.values is None and not self.integer

    @property
    def bounds(self) -> tuple[float, float]:
        """The smallest and largest value it takes."""
        if self.values is not None:
            return min(self.values), max(self.values)
        return self.low, self.high

    @property
    def middle(self) -> float:
        """The middle of the bounds (geometric on a log scale; rounded if integer), or the first value."""
        if self.values is not None:
            return self.values[0]
        if self.scale == "log":
            return math.sqrt(self.low * self.high)
        middle = (self.low + self.high) / 2
        return float(round(middle)) if self.integer else middle

    def contains(self, value: float) -> bool:
        if self.values is not None:
            return value in self.values
        return self.low <= value <= self.high and (not self.integer or float(value).is_integer())


class TunedController(_Strict):
    """A controller of the base experiment and the keys tuned for it."""

    name: str = Field(min_length=1, description="a controller of the base experiment; it starts from its values there")
    label: str = Field("", description="the tuned controller's name in the outputs; default '<name> tuned'")
    space: list[Parameter] = Field(min_length=1, description="the search space")

    @model_validator(mode="after")
    def _unique(self) -> TunedController:
        keys = [(p.scope, p.key) for p in self.space] + [(c.scope, c.key) for p in self.space for c in p.coupled]
        if len(set(keys)) != len(keys):
            raise ValueError(f"{self.name}: a key appears twice in the space: {[k for _, k in keys]}")
        return self

    @property
    def tuned_name(self) -> str:
        return self.label or f"{self.name} tuned"


class Condition(_Strict):
    """A named set of experiment keys applied to the base (noise, payload, reference, duration), and
    how wrong the model-based controllers' models are in it."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    set: dict[str, Any] = Field(default_factory=dict, description="dotted experiment keys and values")
    model_scale: ModelScale | None = Field(
        None,
        description="factors on the model every model-based controller holds (on top of its own model.scale): a "
        "model that is wrong in this condition while the plant is as the base says; null: as configured",
    )

    @model_validator(mode="after")
    def _world_only(self) -> Condition:
        for key in self.set:
            if key.split(".")[0] in CONTROLLER_KEYS:
                raise ValueError(f"condition {self.name}: {key}: a condition sets the world, not the controllers")
        return self


class Conditions(_Strict):
    """Every condition × every seed: one run of each controller on each robot."""

    seeds: list[int] = Field(default_factory=lambda: [0], min_length=1, description="experiment seeds")
    conditions: list[Condition] = Field(default_factory=lambda: [Condition(name="base")], min_length=1)

    @model_validator(mode="after")
    def _unique(self) -> Conditions:
        if len(set(self.seeds)) != len(self.seeds):
            raise ValueError(f"seeds repeat: {self.seeds}")
        names = [c.name for c in self.conditions]
        if len(set(names)) != len(names):
            raise ValueError(f"condition names repeat: {names}")
        return self


class Target(_Strict):
    """A printed number that a run's metric should equal: one robot's joint (from 1)."""

    robot: str = Field(min_length=1, description="the robot's name in the experiment, e.g. parallel")
    joint: int = Field(ge=1, description="joint number, from 1")
    value: float = Field(gt=0, description="the target, in the metric's unit (e.g. Table 4.3's PD MSE, deg²)")

    @property
    def label(self) -> str:
        return f"{self.robot} j{self.joint}"


class Objective(_Strict):
    """What is minimised: per training run, ``metric`` reduced over robots and joints by ``reduce``;
    or, with ``targets``, the distance of the metric to the targets (``reduce`` over the targets of
    |log(ours / target)|); then the mean over the training runs (conditions × seeds). In the base's window."""

    metric: Literal["mse_deg2", "max_abs_error_deg"] = "mse_deg2"
    reduce: Literal["sum", "max", "rms"] = Field(
        "sum", description="over robots × joints of one run, or over the targets' |log ratio| (rms: a smooth "
        "distance, which CMA-ES follows better than the max)"
    )
    targets: list[Target] | None = Field(
        None, min_length=1, description="printed values to reach: the objective is then a distance to them"
    )

    @model_validator(mode="after")
    def _unique(self) -> Objective:
        labels = [t.label for t in self.targets or []]
        if len(set(labels)) != len(labels):
            raise ValueError(f"targets repeat: {labels}")
        return self


class EffortConstraint(_Strict):
    """The comparable-effort rule: each joint's RMS torque in each training run at most ``ratio`` ×
    the baseline's in the same run (the hand-tuned baseline, as the PIm reference), or at most
    ``absolute_nm``. Exactly one of the two."""

    ratio: float | None = Field(None, gt=0, description="× the hand-tuned baseline's RMS torque, per joint and run")
    absolute_nm: float | None = Field(None, gt=0, description="N·m, per joint and run")

    @model_validator(mode="after")
    def _one(self) -> EffortConstraint:
        if (self.ratio is None) == (self.absolute_nm is None):
            raise ValueError("give exactly one of ratio, absolute_nm")
        return self


class SamplerConfig(_Strict):
    """Optuna's sampler, the same for every controller; a fresh one per generation, seeded by
    (seed, generation), so that a resumed study equals an uninterrupted one."""

    kind: str = Field(
        "cmaes",
        description="a registered sampler (mrrsim.tune.samplers.SAMPLERS): cmaes, tpe, random, qmc (a scrambled "
        "Sobol sequence over the whole box, to map a set, not to optimise), or a plugin's",
    )
    seed: int = Field(0, ge=0)
    population: int = Field(8, ge=2, description="candidates asked together, evaluated in one lock-step batch")


class TuneConfig(Pluggable):
    """An equal-budget tuning study of several controllers in closed loop."""

    RESUMABLE: ClassVar[frozenset[str]] = frozenset({"budget", "held_out", "batch_points", "plugins"})
    """Fields a resumed study may change: how far it goes, what it is compared on afterwards and
    where its plugins lie, not what it searched."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", description="names the output directory")
    base: str = Field(description="the experiment config, a path relative to this file")
    set: dict[str, Any] = Field(default_factory=dict, description="keys set on the base first (dotted keys)")
    controllers: list[TunedController] = Field(min_length=1, description="the controllers tuned")
    objective: Objective = Field(Objective())
    effort: EffortConstraint | None = Field(
        EffortConstraint(ratio=1.05), description="the effort constraint (null: none); every run must also finish"
    )
    budget: int = Field(ge=2, description="evaluations per controller, the hand-tuned start included")
    sampler: SamplerConfig = Field(SamplerConfig())
    training: Conditions = Field(Conditions(), description="the conditions tuned on")
    held_out: Conditions | None = Field(
        None,
        description="the conditions the tuned and hand-tuned controllers are compared on (null: no comparison)"
    )
    batch_points: int = Field(100, ge=1, description="experiments per lock-step batch (one task on a worker)")

    @model_validator(mode="after")
    def _check(self) -> TuneConfig:
        names = [c.name for c in self.controllers]
        labels = [c.tuned_name for c in self.controllers]
        if len(set(labels)) != len(labels):
            raise ValueError(f"a controller is tuned twice under one label (give each a label): {labels}")
        if set(labels) & set(names):
            raise ValueError(f"tuned controllers' labels must be unique and differ from the base's names: {labels}")
        return self

    def warnings(self) -> list[str]:
        """What is valid but likely not meant: a population larger than what the budget leaves after
        the hand-tuned start (generation 0), so that the sampler never learns from a whole generation."""
        left, population = self.budget - 1, self.sampler.population
        if population <= left:
            return []
        return [
            f"sampler.population = {population} is more than the {left} evaluations that budget = {self.budget} "
            f"leaves after the hand-tuned start: each controller gets one partial generation, so {self.sampler.kind} "
            f"never learns from a whole one (raise budget to at least {population + 1}, or lower sampler.population)"
        ]


def tuned_subset(data: Any, schema: type, controllers: Sequence[str] = ()) -> Any:
    """A tuning document's tuned ``controllers`` cut to those named (by name or label): the tune
    kind's ``prepare``.

    Parameters
    ----------
    data
        The document.
    schema
        Its schema.
    controllers
        Keep only these tuned controllers; empty: all.
    """
    if controllers:
        select(data, "controllers", controllers, "--controllers")
    return data

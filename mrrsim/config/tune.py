"""Tuning configs (``configs/tune/*.yaml``): which controllers of a base experiment to tune over
which keys, the objective and effort constraint, the budget and sampler, and the training and
held-out conditions."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from mrrsim.config.experiment import _Strict
from mrrsim.config.plugins import Pluggable

#: Keys a condition may not set: a condition is the robot's world (plant, sensing, reference,
#: loop, seed), never the controllers under comparison.
CONTROLLER_KEYS = ("controllers", "tuning", "baseline", "name")


class Parameter(_Strict):
    """One tuned number: a dotted key of the controller's own entry and its bounds."""

    key: str = Field(
        min_length=1,
        description="dotted key of the controller entry, e.g. tuning.kp.1, lambda.0, robust.0.sigma, "
        "consequents.a1.4; a tuning key reads the shared block's value, a value given once for all joints is "
        "spread over the joints when the key indexes one",
    )
    low: float = Field(description="lower bound")
    high: float = Field(description="upper bound")
    scale: Literal["linear", "log"] = Field("linear", description="log: searched in log(value); needs low > 0")

    @model_validator(mode="after")
    def _bounds(self) -> Parameter:
        if not self.low < self.high:
            raise ValueError(f"{self.key}: empty bounds, low {self.low:g} must be < high {self.high:g}")
        if self.scale == "log" and self.low <= 0:
            raise ValueError(f"{self.key}: a log scale needs low > 0, got [{self.low:g}, {self.high:g}]")
        return self


class TunedController(_Strict):
    """A controller of the base experiment and the keys tuned for it."""

    name: str = Field(min_length=1, description="a controller of the base experiment; it starts from its values there")
    label: str = Field("", description="the tuned controller's name in the outputs; default '<name> tuned'")
    space: list[Parameter] = Field(min_length=1, description="the search space")

    @model_validator(mode="after")
    def _unique(self) -> TunedController:
        keys = [p.key for p in self.space]
        if len(set(keys)) != len(keys):
            raise ValueError(f"{self.name}: a key appears twice in the space: {keys}")
        return self

    @property
    def tuned_name(self) -> str:
        return self.label or f"{self.name} tuned"


class Condition(_Strict):
    """A named set of experiment keys applied to the base (noise, payload, reference, duration)."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    set: dict[str, Any] = Field(default_factory=dict, description="dotted experiment keys and values")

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


class Objective(_Strict):
    """What is minimised: per training run, ``metric`` reduced over robots and joints by ``reduce``;
    then the mean over the training runs (conditions × seeds). In the base's window."""

    metric: Literal["mse_deg2", "max_abs_error_deg"] = "mse_deg2"
    reduce: Literal["sum", "max"] = Field("sum", description="over robots × joints of one run")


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

    kind: Literal["cmaes", "tpe", "random"] = "cmaes"
    seed: int = Field(0, ge=0)
    population: int = Field(8, ge=2, description="candidates asked together, evaluated in one lock-step batch")

    @model_validator(mode="after")
    def _cma_population(self) -> SamplerConfig:
        if self.kind == "cmaes" and self.population < 4:  # fewer: its rank-μ update divides by zero
            raise ValueError(f"CMA-ES needs a population of at least 4, got {self.population}")
        return self


class TuneConfig(Pluggable):
    """An equal-budget tuning study of several controllers in closed loop."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", description="names the output directory")
    base: str = Field(description="the experiment config, a path relative to this file")
    set: dict[str, Any] = Field(default_factory=dict, description="keys set on the base first (dotted keys)")
    controllers: list[TunedController] = Field(min_length=1, description="the controllers tuned")
    objective: Objective = Field(Objective())
    effort: EffortConstraint = Field(
        EffortConstraint(ratio=1.05), description="the effort constraint; every run must also finish"
    )
    budget: int = Field(ge=2, description="evaluations per controller, the hand-tuned start included")
    sampler: SamplerConfig = Field(SamplerConfig())
    training: Conditions = Field(Conditions(), description="the conditions tuned on")
    held_out: Conditions = Field(description="the conditions the tuned and hand-tuned controllers are compared on")
    batch_points: int = Field(100, ge=1, description="experiments per lock-step batch (one task on a worker)")

    @model_validator(mode="after")
    def _check(self) -> TuneConfig:
        names = [c.name for c in self.controllers]
        if len(set(names)) != len(names):
            raise ValueError(f"a controller is tuned twice: {names}")
        labels = [c.tuned_name for c in self.controllers]
        if len(set(labels)) != len(labels) or set(labels) & set(names):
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

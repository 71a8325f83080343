"""Calibration configs (``configs/calibrate/*.yaml``): a tuning study whose objective is the
distance to printed targets and whose search is the plant, then the set of accepted plants mapped
by quasi-random samples, then a protocol (a second tuning and a comparison) run on a spread of them."""

from __future__ import annotations

from typing import ClassVar

from pydantic import Field, model_validator

from mrrsim.control.schema import Strict as _Strict
from mrrsim.config.tune import EffortConstraint, Objective, Parameter, SamplerConfig, TuneConfig


class BoxSample(_Strict):
    """How the accepted set is mapped once the optimiser has localised it: per variant, a box around
    the localising trials near the targets, widened by ``margin``, sampled by ``points`` scrambled
    Sobol points; then the box around the plants accepted so far (while none is, around the plants
    within half the first box's distance), widened by ``margin``, sampled again, while they are
    fewer than ``enough`` or touch a side of the last box that is not a bound of the space
    (``rounds`` in all)."""

    points: int = Field(256, ge=2, description="quasi-random points per round and variant")
    rounds: int = Field(3, ge=1, description="rounds of sampling, the first included")
    enough: int = Field(60, ge=1, description="accepted plants per variant after which no round is added for their number")
    near: float = Field(3.0, ge=1, description="a localising trial is near if its distance ≤ near × the tolerance's")
    margin: float = Field(0.25, ge=0, description="each side widened by this × the box's width (log where log)")
    seed: int = Field(0, ge=0)


class Protocol(_Strict):
    """The thesis's own protocol on each of ``plants`` accepted plants chosen to cover the set:
    tune ``space`` (keys of ``tuned``'s entry) under ``effort``, then run every controller of
    ``experiment`` with the tuned values written into its shared tuning block."""

    plants: int = Field(20, ge=1, description="accepted plants, chosen by farthest-point sampling from the centre")
    experiment: str = Field(description="the experiment the protocol runs on each plant, relative to this file")
    tuned: str = Field(description="the controller of that experiment whose values are tuned, e.g. IT2 fixed")
    space: list[Parameter] = Field(min_length=1, description="tuning.* keys, then shared by every controller")
    budget: int = Field(ge=2, description="evaluations per plant")
    sampler: SamplerConfig = Field(SamplerConfig())
    effort: EffortConstraint = Field(EffortConstraint(ratio=1.05), description="against the plant's own baseline")
    objective: Objective = Field(Objective())

    @model_validator(mode="after")
    def _tuning_keys(self) -> Protocol:
        for p in self.space:
            if p.scope != "controller" or not p.key.startswith("tuning."):
                raise ValueError(f"protocol.space: {p.key}: the protocol tunes keys of the shared tuning block only")
        return self


class CalibrateConfig(TuneConfig):
    """A calibration: the plants (and gain mappings, one per tuned variant of the baseline) whose
    runs reach the objective's targets within ``tolerance``, and the protocol on them."""

    RESUMABLE: ClassVar[frozenset[str]] = TuneConfig.RESUMABLE | {"sample", "protocol", "tolerance"}
    """A calibration's box sampling, protocol and tolerance come after its localising studies,
    which they do not change: a resume may change them too."""

    effort: EffortConstraint | None = Field(None, description="none: the targets are the constraint")
    tolerance: float = Field(0.05, gt=0, lt=1, description="a plant is accepted if every target is met within ± this, relative")
    sample: BoxSample = Field(BoxSample())
    protocol: Protocol | None = Field(None, description="what is run on the accepted plants; none: only the set")

    @model_validator(mode="after")
    def _calibration(self) -> CalibrateConfig:
        if self.objective.targets is None:
            raise ValueError("objective.targets: a calibration needs the printed values it reaches")
        if self.held_out is not None:
            raise ValueError("held_out: a calibration has no held-out comparison; its protocol compares")
        names = {c.name for c in self.controllers}
        if len(names) != 1:
            raise ValueError(f"controllers: a calibration tunes variants of one controller, got {sorted(names)}")
        return self


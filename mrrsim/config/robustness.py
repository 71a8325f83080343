"""Robustness example configs (``configs/robustness/*.yaml``), Sec. 5.5."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from mrrsim.control.schema import Strict as _Strict
from mrrsim.config.plugins import Pluggable


class InputSets(_Strict):
    """The thesis's T1 and IT2 Gaussian sets on one input (its MF tables)."""

    mean: list[float]
    sigma: list[float] = Field(description="T1 widths")
    sigma_lower: list[float] = Field(description="IT2 lower widths")
    sigma_upper: list[float] = Field(description="IT2 upper widths")

    @model_validator(mode="after")
    def _lengths(self) -> InputSets:
        k = len(self.mean)
        if not (len(self.sigma) == len(self.sigma_lower) == len(self.sigma_upper) == k):
            raise ValueError("mean, sigma, sigma_lower and sigma_upper need one entry per set")
        return self


class PublishedDesign(_Strict):
    """The thesis's own sets per input and its m, n; one rule per combination of sets."""

    inputs: list[InputSets] = Field(min_length=1)
    m: float
    n: float


class _Printed(_Strict):
    """What every block of printed results names: the table it quotes."""

    table: str = Field(
        "", description="the printed table these come from (mrrsim.robustness.printed), whose EPI and RPI are quoted"
    )


class Resample(_Strict):
    """The thesis's sets on fresh data: its table at ``points`` against our range over ``seeds`` draws."""

    points: int = Field(ge=3, description="sampling points of each draw")
    seeds: int = Field(20, ge=2, description="draws, seeds 0 … seeds − 1")
    table: str = Field(description="the printed table to hold against the range (mrrsim.robustness.printed)")


class ThesisResults(_Printed):
    """What the thesis prints for the example, to show beside ours."""

    e_t1: list[float] = Field(default_factory=list, description="e of T1 per ΔY_des")
    e_it2: list[float] = Field(default_factory=list, description="e of IT2 per ΔY_des")
    r_t1: list[list[float]] = Field(default_factory=list, description="R per ΔY_des (one row), per input")
    r_it2: list[list[float]] = Field(default_factory=list, description="R per ΔY_des (one row), per input")


class FunctionExample(Pluggable):
    """A function approximation example (Examples 1–3 of Sec. 5.5)."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    title: str = ""
    function: str = Field(description="one of mrrsim.robustness.examples.FUNCTIONS, e.g. 'x + 1/x^2'")
    domain: list[tuple[float, float]] = Field(min_length=1, description="per input: drawn uniformly from [low, high]")
    points: int = Field(ge=3, description="sampling (training) points")
    sets: int = Field(ge=2, description="Gaussian sets on each input (one rule per combination)")
    dy_des: list[float] = Field(min_length=1, description="desired output deviations ΔY_des")
    alpha: float = Field(1.0, gt=0, description="bound on +Δx (5.25); the thesis does not print its α")
    beta: float = Field(1.0, gt=0, description="bound on −Δx (5.25); the thesis does not print its β")
    iterations: int = Field(30, ge=1, description="differential-evolution generations of the IT2 design")
    population: int = Field(15, ge=4, description="differential-evolution population (per parameter)")
    widths: Literal["shared", "per_set"] = Field(
        "shared",
        description="IT2 design: one σ_l/σ, σ_u/σ pair for all sets (as the thesis's tables show) or one per set",
    )
    fit_iterations: int = Field(200, ge=1, description="Levenberg–Marquardt residual evaluations of the T1 fit")
    seed: int = Field(0, ge=0)
    published: PublishedDesign | None = None
    thesis: ThesisResults = ThesisResults()
    resample: Resample | None = Field(
        None, description="also run the thesis's sets on other draws (Table 5.5: Example 1B with 100 points)"
    )

    @model_validator(mode="after")
    def _check(self) -> FunctionExample:
        if any(not low < high for low, high in self.domain):
            raise ValueError("each domain must be [low, high] with low < high")
        if self.published is not None and len(self.published.inputs) != len(self.domain):
            raise ValueError(f"published needs sets for each of the {len(self.domain)} inputs")
        if any(d <= 0 for d in self.dy_des):
            raise ValueError("every dy_des must be > 0")
        t, k = self.thesis, len(self.domain)
        for key in ("e_t1", "e_it2"):
            if getattr(t, key) and len(getattr(t, key)) != len(self.dy_des):
                raise ValueError(f"thesis.{key} needs one value per dy_des ({len(self.dy_des)})")
        for key in ("r_t1", "r_it2"):
            rows = getattr(t, key)
            if rows and (len(rows) not in (1, len(self.dy_des)) or any(len(row) != k for row in rows)):
                raise ValueError(f"thesis.{key} needs one row (or one per dy_des) of {k} values, one per input")
        return self


class Signal(_Strict):
    """A plant input u(k) = offset + amplitude·sin(2πk/period)."""

    offset: float = 0.0
    amplitude: float = Field(gt=0)
    period: float = Field(gt=1, description="samples per cycle")


class PlantResults(_Printed):
    """What the thesis prints for the deviated-input simulations (Tables 5.13, 5.16, 5.21)."""

    e_t1: list[float] = Field(default_factory=list, description="e of T1 per deviation")
    e_it2: list[float] = Field(default_factory=list, description="e of IT2 per deviation")


class PlantExample(Pluggable):
    """An identification example (Examples 4 and 5 of Sec. 5.5): a plant whose static parts are
    identified by the TSK systems of ``functions`` (one per unknown function, in the plant's
    order), then simulated with deviated inputs."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    title: str = ""
    plant: str = Field(description="one of mrrsim.robustness.plants.PLANTS, e.g. '0.4 y(k) + f(u(k))'")
    functions: list[FunctionExample] = Field(min_length=1, description="the identification of each unknown function")
    inputs: list[Signal] = Field(min_length=1, description="u_j(k) of each function during the simulation")
    steps: int = Field(ge=2, description="simulated samples k = 0 … steps − 1")
    y0: float = Field(0.0, description="y(0); earlier outputs are zero")
    deviations: list[float] = Field(min_length=1, description="relative input deviations δ: u(k)(1 + δ)")
    thesis: PlantResults = PlantResults()

    @model_validator(mode="after")
    def _check(self) -> PlantExample:
        if len(self.inputs) != len(self.functions):
            raise ValueError(f"inputs needs one signal per function ({len(self.functions)}), got {len(self.inputs)}")
        if any(len(f.domain) != 1 for f in self.functions):
            raise ValueError("each identified function takes one input (its domain has one range)")
        if any(not 0 < d < 1 for d in self.deviations):
            raise ValueError("every deviation must be in (0, 1)")
        for key in ("e_t1", "e_it2"):
            if getattr(self.thesis, key) and len(getattr(self.thesis, key)) != len(self.deviations):
                raise ValueError(f"thesis.{key} needs one value per deviation ({len(self.deviations)})")
        return self


def example_schema(data: object, source: str = "") -> type[FunctionExample] | type[PlantExample]:
    """The schema of a robustness config: an identification example if it names a plant.

    Parameters
    ----------
    data
        The config document.
    source
        Its name in errors (unused: every document has a schema).
    """
    return PlantExample if isinstance(data, dict) and "plant" in data else FunctionExample

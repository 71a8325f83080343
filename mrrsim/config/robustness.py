"""Robustness example configs (``configs/robustness/*.yaml``), Sec. 5.5."""

from __future__ import annotations

from pydantic import Field, model_validator

from mrrsim.config.experiment import _Strict


class PublishedDesign(_Strict):
    """The thesis's own T1 and IT2 sets (its MF tables) and its m, n, for one input."""

    mean: list[float]
    sigma: list[float] = Field(description="T1 widths")
    sigma_lower: list[float] = Field(description="IT2 lower widths")
    sigma_upper: list[float] = Field(description="IT2 upper widths")
    m: float
    n: float

    @model_validator(mode="after")
    def _lengths(self) -> PublishedDesign:
        k = len(self.mean)
        if not (len(self.sigma) == len(self.sigma_lower) == len(self.sigma_upper) == k):
            raise ValueError("mean, sigma, sigma_lower and sigma_upper need one entry per set")
        return self


class ThesisResults(_Strict):
    """What the thesis prints for the example, to show beside ours."""

    e_t1: list[float] = Field(default_factory=list, description="e of T1 per ΔY_des")
    e_it2: list[float] = Field(default_factory=list, description="e of IT2 per ΔY_des")
    r_t1: float | None = None
    r_it2: float | None = None


class FunctionExample(_Strict):
    """A single-input function approximation example (Example 1 of Sec. 5.5)."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    title: str = ""
    function: str = Field(description="one of mrrsim.robustness.examples.FUNCTIONS, e.g. 'x + 1/x^2'")
    domain: tuple[float, float] = Field(description="inputs drawn uniformly from [low, high]")
    points: int = Field(ge=3, description="sampling (training) points")
    sets: int = Field(ge=2, description="Gaussian sets on the input")
    dy_des: list[float] = Field(min_length=1, description="desired output deviations ΔY_des")
    alpha: float = Field(1.0, gt=0, description="bound on +Δx (5.25); the thesis does not print its α")
    beta: float = Field(1.0, gt=0, description="bound on −Δx (5.25); the thesis does not print its β")
    iterations: int = Field(30, ge=1, description="differential-evolution generations of the IT2 design")
    seed: int = Field(0, ge=0)
    published: PublishedDesign | None = None
    thesis: ThesisResults = ThesisResults()

    @model_validator(mode="after")
    def _check(self) -> FunctionExample:
        if not self.domain[0] < self.domain[1]:
            raise ValueError("domain must be [low, high] with low < high")
        if any(d <= 0 for d in self.dy_des):
            raise ValueError("every dy_des must be > 0")
        return self

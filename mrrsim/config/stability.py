"""Stability configs (``configs/stability/*.yaml``): a loop of Sec. 3.3 and what to ask of it.

Only the SISO A2-C0 loop (Sec. 3.3, Example 1 case a) has a schema so far; the MIMO TS loops
of Sec. 3.4 (cases b–d) follow.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from mrrsim.config.experiment import _Strict


class IT2Gaussian(_Strict):
    """An IT2 Gaussian with fixed mean and uncertain width: upper MF σ_upper, lower MF σ_lower."""

    mean: float
    sigma_lower: float = Field(gt=0)
    sigma_upper: float = Field(gt=0)

    @model_validator(mode="after")
    def _widths(self) -> IT2Gaussian:
        if self.sigma_lower > self.sigma_upper:
            raise ValueError(f"sigma_lower {self.sigma_lower} exceeds sigma_upper {self.sigma_upper}")
        return self


class TuningPoint(_Strict):
    """One controller tuning (m′, n′), with the P the thesis printed for it, if any."""

    mp: float = Field(gt=0, description="m′, the controller's lower-term weight (3.55)")
    np_: float = Field(gt=0, alias="np", description="n′, the controller's upper-term weight (3.55)")
    thesis_P: list[list[float]] | None = Field(None, description="the thesis's P for this tuning")


class Grid(_Strict):
    """A uniform grid of (m′, n′) over which the certificates are compared."""

    mp: tuple[float, float] = Field(description="m′ range [low, high]")
    np_: tuple[float, float] = Field(alias="np", description="n′ range [low, high]")
    points: int = Field(12, ge=2, le=200, description="points per axis")


class SisoStabilityCase(_Strict):
    """The SISO IT2 TSK A2-C0 loop of Sec. 3.3: rules x^i(k+1) = a^i·[x(k), …] + b^i u(k) and
    u^l = c^l·[x(k), …], with the m/n engine on both sides."""

    kind: Literal["siso"]
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    title: str = ""
    a: list[list[float]] = Field(min_length=1, description="plant rule coefficients a^i_j, one row per rule")
    b: list[float] = Field(min_length=1, description="plant input gains b^i")
    c: list[list[float]] = Field(min_length=1, description="controller rule coefficients c^l_j")
    m: float = Field(gt=0, description="plant's lower-term weight (3.62)")
    n: float = Field(gt=0, description="plant's upper-term weight (3.62)")
    plant_sets: list[list[IT2Gaussian]] = Field(description="antecedent set of each plant rule on x(k), x(k−1), …")
    controller_sets: list[list[IT2Gaussian]] = Field(description="antecedent set of each controller rule")
    state_box: tuple[float, float] = Field(description="bounds on the states, for falsification and bounds")
    tuning: list[TuningPoint] = Field(min_length=1, description="the (m′, n′) of the thesis's table")
    grid: Grid | None = Field(None, description="compare the certificates over this (m′, n′) grid")
    history: list[float] = Field(description="initial samples x(1), x(2), … for the response plot")
    steps: int = Field(30, ge=1, description="samples simulated after the initial ones")
    seed: int = Field(0, ge=0, description="seeds the falsification's random states and weights")

    @model_validator(mode="after")
    def _shapes(self) -> SisoStabilityCase:
        order = len(self.a[0])
        if any(len(row) != order for row in self.a + self.c):
            raise ValueError(f"every row of a and c needs {order} coefficients (the order of the first row of a)")
        if len(self.b) != len(self.a):
            raise ValueError(f"b has {len(self.b)} gains for {len(self.a)} plant rules")
        if [len(r) for r in self.plant_sets] != [order] * len(self.a):
            raise ValueError(f"plant_sets needs {len(self.a)} rules × {order} sets")
        if [len(r) for r in self.controller_sets] != [order] * len(self.c):
            raise ValueError(f"controller_sets needs {len(self.c)} rules × {order} sets")
        if len(self.history) != order:
            raise ValueError(f"history needs {order} initial samples")
        if not self.state_box[0] < self.state_box[1]:
            raise ValueError("state_box must be [low, high] with low < high")
        for point in self.tuning:
            if point.thesis_P is not None and (
                len(point.thesis_P) != order or any(len(r) != order for r in point.thesis_P)
            ):
                raise ValueError(f"thesis_P of (m′, n′) = ({point.mp}, {point.np_}) must be {order}×{order}")
        return self

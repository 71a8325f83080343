"""Stability configs (``configs/stability/*.yaml``): a loop of Sec. 3.3 and what to ask of it.

The SISO A2-C0 loop (Sec. 3.3, Example 1 case a); under a T1 TS plant model and an IT2 TS
controller (Sec. 3.4): the inverted pendulum (case b), the model car (case c) and Chua's
circuit (case d).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from mrrsim.control.schema import Strict as _Strict
from mrrsim.config.plugins import Pluggable

#: The most samples a stability case's simulated response may take (its horizon, at 1 ms or per step).
MAX_CASE_SAMPLES = 10**6


def _matrices(value, name: str, ndim: int) -> np.ndarray:
    """``value`` as a rectangular array of ``ndim`` axes, or an error naming the key."""
    try:
        array = np.array(value, dtype=float)
    except ValueError:
        raise ValueError(f"{name} must be a rectangular array (every row the same length)") from None
    if array.ndim != ndim:
        raise ValueError(f"{name} must have {ndim} axes, got shape {array.shape}")
    return array


def _check_ts(A, b, F, b_axes: int) -> int:
    """Shapes of a TS loop's A (r, n, n), b and F; returns n."""
    A = _matrices(A, "A", 3)
    if A.shape[1] != A.shape[2]:
        raise ValueError(f"A must hold square matrices, got shape {A.shape}")
    b, F = _matrices(b, "b", b_axes), _matrices(F, "F", b_axes)
    n = A.shape[1]
    if not (A.shape[0] == b.shape[0] == F.shape[0]):
        raise ValueError(f"A, b and F need one entry per rule: {A.shape[0]}, {b.shape[0]}, {F.shape[0]}")
    if b.shape[1] != n or F.shape[-1] != n or (b_axes == 3 and b.shape[2] != F.shape[1]):
        raise ValueError(f"b must be (rules, {n}, inputs) and F (rules, inputs, {n}): got {b.shape} and {F.shape}")
    return n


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

    m_prime: float = Field(gt=0, alias="mp", description="m′, the controller's lower-term weight (3.55)")
    n_prime: float = Field(gt=0, alias="np", description="n′, the controller's upper-term weight (3.55)")
    thesis_P: list[list[float]] | None = Field(None, description="the thesis's P for this tuning")


class Grid(_Strict):
    """A uniform grid of (m′, n′) over which the certificates are compared."""

    m_prime: tuple[float, float] = Field(alias="mp", description="m′ range [low, high]")
    n_prime: tuple[float, float] = Field(alias="np", description="n′ range [low, high]")
    points: int = Field(12, ge=2, le=200, description="points per axis")


class SisoStabilityCase(Pluggable):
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
    grid: Grid | None = Field(None, description="compare the certificates over this (m′, n′) grid (Algorithm 2)")
    thesis_bounds: tuple[tuple[float, float], tuple[float, float]] | None = Field(
        None, description="the thesis's bounds on m′ and n′, to print beside ours"
    )
    history: list[float] = Field(description="initial samples x(1), x(2), … for the response plot")
    steps: int = Field(30, ge=1, le=MAX_CASE_SAMPLES, description="samples simulated after the initial ones")
    seed: int = Field(0, ge=0, description="seeds the falsification's random states and weights")
    trajectories: int = Field(
        200,
        ge=1,
        description="random trajectories (40 steps each) per falsification of a certificate's P with random "
        "weights; the loop's own rules get a quarter of them",
    )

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
                raise ValueError(f"thesis_P of (m′, n′) = ({point.m_prime}, {point.n_prime}) must be {order}×{order}")
        return self


class TransientRow(_Strict):
    """One controller's rise and settling times as the thesis prints them (null: unstable)."""

    controller: Literal["linear", "T1", "nonlinear", "IT2"]
    times: list[tuple[float, float] | None] = Field(description="(t_r, t_s) per initial angle, s; null: unstable")


class PendulumCase(Pluggable):
    """The inverted pendulum of Example 1 case b: a T1 TS model (3.134)–(3.135) with gains
    (3.136), an IT2 TS controller (3.104), continuous-time LMIs (3.137), and (3.131)–(3.133)."""

    kind: Literal["pendulum"]
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    title: str = ""
    A: list[list[list[float]]] = Field(description="plant rule matrices A_i")
    b: list[list[float]] = Field(description="plant rule input vectors b_i")
    F: list[list[float]] = Field(description="controller rule gains f^j (u = f^j x)")
    m_prime: float = Field(gt=0, alias="mp", description="m′ (3.104)")
    n_prime: float = Field(gt=0, alias="np", description="n′ (3.104)")
    thesis_P: list[list[float]] | None = Field(None, description="the thesis's P (3.138)")
    spread: float = Field(0.2, ge=0, lt=1, description="relative width of the IT2 sets' footprint (Fig. 3.5)")
    e1: float = Field(-2.0, lt=0, description="closed-loop eigenvalue of the nonlinear controller (3.133)")
    e2: float = Field(-2.0, lt=0, description="closed-loop eigenvalue of the nonlinear controller (3.133)")
    initial_angles: list[float] = Field(min_length=1, description="x₁(0), rad")
    duration: float = Field(
        6.0, gt=0, le=MAX_CASE_SAMPLES * 1e-3, description="simulated time, s (sampled every 1 ms: at most 1000 s)"
    )
    thesis_table: list[TransientRow] = Field(default_factory=list, description="Table 3.2 as printed")
    seed: int = Field(0, ge=0, description="seeds the falsification's random states and weights")
    angle_sweep: int = Field(
        24, ge=0, le=1000, description="x₁(0) evenly inside (0, π/2), to test Fig. 3.7's 'stable for all' (0: none)"
    )

    @model_validator(mode="after")
    def _shapes(self) -> PendulumCase:
        _check_ts(self.A, self.b, self.F, 2)
        for row in self.thesis_table:
            if len(row.times) != len(self.initial_angles):
                raise ValueError(f"thesis_table row {row.controller} needs one entry per initial angle")
        return self


class TsCase(Pluggable):
    """A T1 TS plant model under an IT2 TS controller (Sec. 3.4): the car of Example 2 case c
    (discrete, (3.118)) or Chua's circuit of case d (continuous, (3.137))."""

    kind: Literal["car", "chua"]
    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
    title: str = ""
    A: list[list[list[float]]] = Field(description="plant rule matrices A_i")
    b: list[list[list[float]]] = Field(description="plant rule input matrices b_i (n × inputs)")
    F: list[list[list[float]]] = Field(description="controller rule gains F_j (inputs × n)")
    m_prime: float = Field(alias="mp", description="m′ (3.104)")
    n_prime: float = Field(alias="np", description="n′ (3.104)")
    thesis_P: list[list[float]] | None = Field(None, description="the thesis's P")
    thesis_H: dict[str, list[list[float]]] | None = Field(
        None, description="the thesis's printed H_t by the G's they pair (e.g. '(G112+G121)/2'), to compare"
    )
    spread: float = Field(0.2, ge=0, lt=1, description="width of the IT2 sets' footprint")
    state_box: list[tuple[float, float]] | None = Field(
        None, description="car: [low, high] per state, over which the bounds on m′ and n′ are estimated"
    )
    thesis_bounds: tuple[tuple[float, float], tuple[float, float]] | None = Field(
        None, description="the thesis's bounds on m′ and n′, to print beside ours"
    )
    initial: list[float] = Field(description="initial state x(0)")
    duration: float = Field(
        gt=0, description="simulated time: s (chua, sampled every 1 ms: at most 1000 s) or steps (car: at most 10⁶)"
    )
    steering_limit: float | None = Field(None, gt=0, description="car: |u| limit, rad")
    control_on: float = Field(0.0, ge=0, description="chua: time the controllers are switched on, s")
    thesis_transients: dict[str, tuple[float, float]] = Field(
        default_factory=dict, description="controller -> (t_r, t_s) as the thesis prints them, s"
    )
    seed: int = Field(0, ge=0)

    @model_validator(mode="after")
    def _shapes(self) -> TsCase:
        samples = self.duration if self.kind == "car" else self.duration / 1e-3
        if samples > MAX_CASE_SAMPLES:
            raise ValueError(
                f"duration: {self.duration:g} is {samples:.3g} samples; a case may take at most {MAX_CASE_SAMPLES:.0e}"
            )
        n = _check_ts(self.A, self.b, self.F, 3)
        if len(self.initial) != n:
            raise ValueError(f"initial needs {n} states")
        return self

"""Robust modifications of the gradient adaptive law, and the noise band that sizes a dead zone.

The varying controllers' law Θ̇ = F⁻¹Xᵀr (Sec. 4.3) has no robustness modification, so that
measurement noise, which keeps r from averaging to zero, drives Θ without bound: the classic
parameter drift of adaptive control (Ioannou & Sun, *Robust Adaptive Control*, 1996, Sec. 8.4).
Each row of a :class:`~mrrsim.control.fuzzy_pd.FuzzyPD` law may use any of the standard fixes (a
varying controller's ``robust:`` is one or a list), written around the configured consequents
Θ₀ rather than around 0; the compensator's weights Ŵ (:mod:`mrrsim.control.compensator`) take the
same, around Ŵ₀ = 0:

- σ-modification (Ioannou & Kokotović 1983; Ioannou & Sun Sec. 8.5.2, fixed σ):
  Θ̇ = F⁻¹(Xᵀr − σ(Θ − Θ₀)). Without excitation Θ − Θ₀ decays as exp(−σF⁻¹t).
- e-modification (Narendra & Annaswamy 1987; Ioannou & Sun Sec. 8.5.3):
  Θ̇ = F⁻¹(Xᵀr − ν|r|(Θ − Θ₀)), a leakage that vanishes with the error.
- Projection (Ioannou & Sun Sec. 8.5.4, discrete form): after each step Θ is put back on the
  ball ‖Θ − Θ₀‖ ≤ M (per joint) if it left it, Θ ← Θ₀ + M(Θ − Θ₀)/‖Θ − Θ₀‖.
- Dead zone (Ioannou & Sun Sec. 8.5.6, continuous form): the law sees
  r_δ = sign(r)·max(|r| − δ, 0), so that no adaptation happens on an r the noise alone explains;
  δ defaults to three standard deviations of r's noise (:func:`noise_band`).

Every step is integrated over the control period T like the plain law (explicit Euler), so
σ-modification alone shrinks Θ − Θ₀ by the factor (1 − Tσ/f) per tick for F = f·I. The
modifications run inside the fuzzy-PD kernel (:func:`mrrsim.control.kernels._adapt`, and
:func:`~mrrsim.control.kernels._compensate` for Ŵ); this module holds their configs.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, Sequence, Union

import numpy as np
from pydantic import Field

from mrrsim.control.rate import RateFilter
from mrrsim.control.schema import Strict, per_joint


class NoRobustness(Strict):
    """The plain gradient law of Sec. 4.3: Θ̇ = F⁻¹Xᵀr."""

    kind: Literal["none"] = "none"


class SigmaModification(Strict):
    """Θ̇ = F⁻¹(Xᵀr − σ(Θ − Θ₀)): leakage toward the configured consequents."""

    kind: Literal["sigma"]
    sigma: float = Field(gt=0, description="σ, in the units of Xᵀr (Θ − Θ₀ decays at σ/f per second for F = f·I)")


class EModification(Strict):
    """Θ̇ = F⁻¹(Xᵀr − ν|r|(Θ − Θ₀)): leakage in proportion to the filtered error."""

    kind: Literal["e_modification"]
    nu: float = Field(gt=0, description="ν, per unit of |r|")


class Projection(Strict):
    """Θ kept on the ball ‖Θ − Θ₀‖ ≤ M of each joint."""

    kind: Literal["projection"]
    radius: float = Field(gt=0, description="M, the largest ‖Θ − Θ₀‖ (Euclidean, over a joint's 2M parameters)")


class DeadZone(Strict):
    """No adaptation while |r| ≤ δ; beyond it the law sees |r| − δ."""

    kind: Literal["dead_zone"]
    width: float | list[float] | None = Field(
        None,
        description="δ on r (normalised units), per joint or for all; null: `sigmas` standard deviations of r's "
        "sensor noise",
    )
    sigmas: float = Field(3.0, gt=0, description="how many standard deviations of r's noise make δ, when width is null")


RobustConfig = Annotated[
    Union[NoRobustness, SigmaModification, EModification, Projection, DeadZone], Field(discriminator="kind")
]


def robust_parameters(modifications: Sequence[Any], n_joints: int, where: str) -> dict[str, Any]:
    """The (sigma, nu, radius, dead_zone) a law takes for a list of modifications; the plain law's
    0, 0, ∞ and zeros for those absent. ``where`` names the config key in errors."""
    out: dict[str, Any] = {"sigma": 0.0, "nu": 0.0, "radius": np.inf, "dead_zone": np.zeros(n_joints)}
    for m in modifications:
        if m.kind == "sigma":
            out["sigma"] = m.sigma
        elif m.kind == "e_modification":
            out["nu"] = m.nu
        elif m.kind == "projection":
            out["radius"] = m.radius
        elif m.kind == "dead_zone":
            if m.width is None:
                raise ValueError(
                    f"{where}: a dead zone's null width is sized from the run's sensor, and no run is planned"
                )
            out["dead_zone"] = per_joint(m.width, n_joints, f"{where}.width")
    return out


def as_list(robust: Any) -> list[Any]:
    """A ``robust:`` value (one modification or a list) as a list."""
    return list(robust) if isinstance(robust, list) else [robust]


def kinds(robust: Any) -> list[str]:
    """The modifications' kinds other than none; each may appear once."""
    found = [m.kind for m in as_list(robust) if m.kind != "none"]
    if len(set(found)) != len(found):
        raise ValueError(f"robust: each modification at most once, got {found}")
    return found


def sized(robust: Any, band: Sequence[float]) -> Any:
    """``robust`` (one modification or a list, returned in the same form) with every dead zone of null
    width given ``sigmas`` × ``band``, the per-joint standard deviation of r's sensor noise."""
    out = [
        m.model_copy(update={"width": [m.sigmas * b for b in band]}) if m.kind == "dead_zone" and m.width is None else m
        for m in as_list(robust)
    ]
    return out if isinstance(robust, list) else out[0]


def unsized(robust: Any) -> bool:
    """Whether ``robust`` has a dead zone whose width the run's sensor is to size."""
    return any(m.kind == "dead_zone" and m.width is None for m in as_list(robust))


def active(sigma: Any, nu: Any, radius: Any, dead_zone: Any) -> tuple[bool, bool, bool]:
    """Whether any row leaks (σ or ν > 0), projects (a finite M) or has a dead zone (δ > 0): the
    kernel's flags for the modifications it must run."""
    leaks = bool(np.any(np.asarray(sigma) > 0) or np.any(np.asarray(nu) > 0))
    return leaks, bool(np.any(np.isfinite(radius))), bool(np.any(np.asarray(dead_zone) > 0))


def noise_band(
    noise_std: float,
    resolution: float | None,
    rate: RateFilter,
    e_scale: float,
    e_dot_scale: float,
    lam: float,
) -> float:
    """The standard deviation of r = ė_n + Λe_n that the angle sensor alone causes, per joint.

    The angle error is the noise (std ``noise_std``, rad) plus the quantization of
    ``resolution`` (uniform, std res/√12), taken as white with variance σ². The rate estimate
    (:class:`~mrrsim.control.rate.RateFilter`, or its ``noise`` filter: the observer's correction)
    answers a noise sample nₖ with h₀ = D at once and h_i later
    (:meth:`~mrrsim.control.rate.RateFilter.impulse`). With e_n = e/e_scale and
    ė_n = ė/e_dot_scale, r's coefficient on nₖ is c₀ = h₀/e_dot_scale + Λ/e_scale, so that

        Var r = σ²·[c₀² + Σ_{i≥1} h_i² / e_dot_scale²],

    which for the low-pass (h₀ = α/T, h_i = −α²(1 − α)^(i−1)/T) is σ²·[c₀² + α³/((2 − α)·(T·e_dot_scale)²)]
    and for the plain difference with Λ = 0 the familiar 2σ²/(T·e_dot_scale)². Clipping of e_n,
    ė_n to [−1, 1] is ignored (it only lowers the variance).
    """
    variance = noise_std**2 + (0.0 if resolution is None else resolution**2 / 12.0)
    noise = rate.noise or rate
    c0 = noise.d / e_dot_scale + lam / e_scale
    return math.sqrt(variance * (c0**2 + noise.tail_gain() / e_dot_scale**2))

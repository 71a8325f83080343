"""Joint-rate estimates from measured angles, as a controller on the real robot must make them.

The thesis's controllers need ė, but its robot measures only angles (encoders over CAN), so
mrrsim's controllers never see the true rate: they see one of these estimates. Each is a linear,
time-invariant filter per joint, held as its state-space form (at most three states)::

    q̇̂_k = C·x_k + D·q_k,    x_{k+1} = A·x_k + B·q_k,

which the controller's kernel runs (:func:`mrrsim.control.kernels.track`). After a reset the
first tick returns the assumed rate v₀ and sets x = s_q·q + s_v·v₀. The estimators are a
registry (:data:`RATE_ESTIMATORS`), chosen by ``sensor.rate`` in a config:

- ``difference``: (q_k − q_{k−1})/T, the thesis's choice and ``configs/paper.yaml``'s;
- ``lowpass``: the difference through the exact discretisation of 1/(τs + 1), τ = 1/(2π·cutoff):
  y_k = y_{k−1} + α(d_k − y_{k−1}), α = 1 − exp(−T/τ) (10 Hz was ``configs/paper_handtuned.yaml``'s
  before the observer);
- ``kalman``: the steady-state Kalman filter of a constant-velocity (α–β) or constant-acceleration
  (α–β–γ) model of each joint, its process noise piecewise constant over a tick (Bar-Shalom, Li &
  Kirubarajan, *Estimation with Applications to Tracking and Navigation*, 2001, §6.3.2–6.3.3), its
  measurement noise the encoder's (noise std and quantisation step Δ, variance σ² + Δ²/12);
- ``observer``: the robot's own model predicts each tick, the encoder corrects it with a Kalman
  filter's gains, optionally with a held unmodelled acceleration as a third state (the loop's
  :mod:`mrrsim.sim.observer`; the kernel passes its estimate through, and its answer to noise
  is its correction filter's: :attr:`RateFilter.noise`). ``configs/paper_handtuned.yaml``'s choice
  for long noisy runs.

:meth:`RateFilter.noise_gain`, :meth:`RateFilter.delay` and :meth:`RateFilter.ramp_lag` give
each estimator's noise and lag in closed form.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing
from typing import Any, Callable, Literal

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from pydantic import Field

from mrrsim.control.schema import Strict
from mrrsim.registry import Registry

FloatArray = NDArray[np.float64]
STATES = 3
"""The most states an estimator has: the kernel's state per joint."""


@dataclasses.dataclass(frozen=True, eq=False)
class RateFilter:
    """A rate estimator's state-space form at control period ``period`` (s): ``a`` (3, 3), ``b``,
    ``c``, ``start_q``, ``start_rate`` (3,), ``d`` (1/s), unused states zero.

    Parameters
    ----------
    period
        The control period, s.
    a
        A, (3, 3).
    b, c
        B and C, (3,).
    d
        D, 1/s.
    start_q, start_rate
        How the state starts from the first angle and rate, (3,).
    """

    period: float
    a: FloatArray
    b: FloatArray
    c: FloatArray
    d: float
    start_q: FloatArray
    start_rate: FloatArray
    noise: RateFilter | None = None
    """The linear filter whose answer to angle noise the estimate shares, where this one, which
    the kernel runs, does not show it (the observer's correction); None: this filter."""

    def coefficients(self) -> FloatArray:
        """A, B, C, D, s_q, s_v flattened (22 floats), as the kernel reads them."""
        return np.concatenate([self.a.ravel(), self.b, self.c, [self.d], self.start_q, self.start_rate])

    def impulse(self, n: int) -> FloatArray:
        """The response h_0…h_{n−1} (1/s) of q̇̂ to a unit step of q at one tick: h_0 = D, h_i = C·A^(i−1)·B.

        Parameters
        ----------
        n
            How many ticks.
        """
        out, x = np.empty(n), self.b.copy()
        out[0] = self.d
        for i in range(1, n):
            out[i] = self.c @ x
            x = self.a @ x
        return out

    def noise_gain(self) -> float:
        """Var(q̇̂)/σ² for white angle noise of variance σ², 1/s²: D² + C·P·Cᵀ with P = A·P·Aᵀ + B·Bᵀ,
        summed by doubling (P₂ₙ = Pₙ + Aⁿ·Pₙ·Aⁿᵀ: 2⁶⁰ terms at most), which, unlike a Lyapunov
        solver, stays exact when A's entries span many orders of magnitude (a Kalman filter's)."""
        p, power = np.outer(self.b, self.b), self.a.copy()
        for _ in range(60):
            p = p + power @ p @ power.T
            power = power @ power
            if not np.any(np.abs(power) > 1e-300):
                break
        return float(self.d**2 + self.c @ p @ self.c)

    def tail_gain(self) -> float:
        """Σ_{i≥1} h_i², 1/s²: the noise gain less the same tick's D²."""
        return self.noise_gain() - self.d**2

    def response(self, frequency_hz: float) -> complex:
        """H(e^{jωT}) = D + C·(zI − A)⁻¹·B, the estimate per unit of q at ``frequency_hz``.

        Parameters
        ----------
        frequency_hz
            The frequency, Hz.
        """
        z = np.exp(1j * 2 * np.pi * frequency_hz * self.period)
        return complex(self.d + self.c @ np.linalg.solve(z * np.eye(STATES) - self.a, self.b))

    def delay(self, frequency_hz: float) -> float:
        """The lag (s) of the estimate of a sine's rate: −arg(H/(jω))/ω.

        Parameters
        ----------
        frequency_hz
            The sine's frequency, Hz.
        """
        omega = 2 * np.pi * frequency_hz
        return -float(np.angle(self.response(frequency_hz) / (1j * omega))) / omega

    def ramp_lag(self) -> float:
        """τ (s) with q̇̂ → c·(t − τ) for q = c·t²/2 (a ramp of rate): −(T²/2)·Σ i²·h_i, with
        Σ_{i≥1} i²·A^(i−1) = (I + A)(I − A)⁻³."""
        eye = np.eye(STATES)
        inverse = np.linalg.inv(eye - self.a)
        moment = self.c @ (eye + self.a) @ inverse @ inverse @ inverse @ self.b
        return -float(self.period**2 / 2 * moment)


def _filter(period: float, a, b, c, d: float, start_q, start_rate) -> RateFilter:
    padded = np.zeros((STATES, STATES))
    a = np.atleast_2d(np.asarray(a, dtype=float))
    padded[: a.shape[0], : a.shape[1]] = a

    padded.flags.writeable = False  # a filter may be shared (kalman's are cached)

    def vector(v) -> FloatArray:
        out = np.zeros(STATES)
        out[: len(v)] = v
        out.flags.writeable = False
        return out

    return RateFilter(period, padded, vector(b), vector(c), float(d), vector(start_q), vector(start_rate))


def difference(period: float) -> RateFilter:
    """(q_k − q_{k−1})/T: x = q_{k−1}."""
    return _filter(period, [[0.0]], [1.0], [-1.0 / period], 1.0 / period, [1.0], [0.0])


def lowpass(period: float, cutoff_hz: float) -> RateFilter:
    """The difference through the first-order low-pass: x = (q_{k−1}, y_{k−1}), α = 1 − exp(−2π·cutoff·T)."""
    alpha = 1.0 - math.exp(-2 * math.pi * cutoff_hz * period)
    g = alpha / period
    return _filter(period, [[0.0, 0.0], [-g, 1.0 - alpha]], [1.0, g], [-g, 1.0 - alpha], g, [1.0, 0.0], [0.0, 1.0])


@functools.lru_cache(maxsize=256)
def kalman(period: float, measurement_std: float, process_std: float, order: int = 2) -> RateFilter:
    """The steady-state Kalman filter of a joint as ``order`` integrators (2: position and rate,
    the α–β filter; 3: with acceleration, the α–β–γ filter) driven by a piecewise-constant highest
    derivative of std ``process_std`` (rad/s² or rad/s³), observing the angle with std
    ``measurement_std`` (rad). x is the updated estimate; q̇̂ its rate.

    F = exp of the integrator chain over T, Q = σ_w²·g·gᵀ with g = (Tⁿ/n!, …, T), R = σ_v²;
    K from the discrete Riccati equation; then x_{k+1} = (I − KH)F·x_k + K·q_k. The Riccati
    equation is solved in units of T (x̃_i = x_i·Tⁱ, so that F has no T in it), where it stays
    well conditioned for a 100 Hz loop on a 409600-count encoder. Solved once per arguments (a
    suite's runs share their filter; the filter is frozen)."""
    if not (measurement_std > 0 and process_std > 0):
        raise ValueError(f"a Kalman rate filter needs noise stds > 0, got {measurement_std}, {process_std}")
    f = np.array([[1.0 / math.factorial(j - i) if j >= i else 0.0 for j in range(order)] for i in range(order)])
    g = np.array([1.0 / math.factorial(order - i) for i in range(order)])
    h = np.zeros((1, order))
    h[0, 0] = 1.0
    q = (process_std * period**order) ** 2 * np.outer(g, g)
    predicted = scipy.linalg.solve_discrete_are(f.T, h.T, q, np.array([[measurement_std**2]]))
    scaled_gain = predicted @ h.T / (h @ predicted @ h.T + measurement_std**2)
    scale = period ** np.arange(order)  # x_i = x̃_i / Tⁱ
    gain = scaled_gain / scale[:, None]
    a = (np.eye(order) - scaled_gain @ h) @ f * scale[None, :] / scale[:, None]
    start_q, start_rate = np.eye(order)[0], np.eye(order)[1]
    return _filter(period, a, gain[:, 0], a[1], gain[1, 0], start_q, start_rate)


# -- the registry ----------------------------------------------------------------------------------


class DifferenceRate(Strict):
    """The backward difference (q_k − q_{k−1})/T."""

    kind: Literal["difference"] = Field("difference", description="the estimator (mrrsim.control.RATE_ESTIMATORS)")


class LowpassRate(Strict):
    """The backward difference through a first-order low-pass of ``cutoff_hz``."""

    kind: Literal["lowpass"] = Field("lowpass", description="the estimator (mrrsim.control.RATE_ESTIMATORS)")
    cutoff_hz: float = Field(gt=0, description="the low-pass cutoff, Hz, below the control loop's Nyquist frequency")


MEASUREMENT_STD_DEG = Field(
    None, gt=0, description="the angle's noise std, deg; null: the encoder's (noise_std_deg and Δ/√12)"
)


def _measurement_std(config: Any, encoder_std: float) -> float:
    """The angle noise std (rad) a Kalman estimator's gains are made for: its
    ``measurement_std_deg``, else the encoder's ``encoder_std``."""
    return encoder_std if config.measurement_std_deg is None else math.radians(config.measurement_std_deg)


class KalmanRate(Strict):
    """The steady-state Kalman filter of each joint (α–β or α–β–γ)."""

    kind: Literal["kalman"] = Field("kalman", description="the estimator (mrrsim.control.RATE_ESTIMATORS)")
    model: Literal["constant_velocity", "constant_acceleration"] = Field(
        "constant_velocity", description="α–β (rate held over a tick) or α–β–γ (acceleration held)"
    )
    process_std: float = Field(
        gt=0,
        description="std of the piecewise-constant acceleration (constant_velocity, rad/s²) or jerk "
        "(constant_acceleration, rad/s³) driving the model",
    )
    measurement_std_deg: float | None = MEASUREMENT_STD_DEG


class ObserverRate(Strict):
    """The model-based observer (:mod:`mrrsim.sim.observer`): the robot's dynamics predict each
    tick from the applied torque, the encoder corrects with the steady-state Kalman gains of
    ``process_std``; with ``disturbance: acceleration`` it also estimates a held acceleration the
    model lacks (an unmodelled payload or friction), as the α–β–γ filter's third state."""

    kind: Literal["observer"] = Field("observer", description="the estimator (mrrsim.control.RATE_ESTIMATORS)")
    disturbance: Literal["none", "acceleration"] = Field(
        "none",
        description="none: the model's error is white (α–β gains); acceleration: a held unmodelled "
        "acceleration per joint, estimated as a third state (α–β–γ gains)",
    )
    process_std: float = Field(
        gt=0,
        description="std of the model's error: a piecewise-constant acceleration (disturbance none, "
        "rad/s²) or the piecewise-constant rate of change of the held acceleration (acceleration, rad/s³)",
    )
    measurement_std_deg: float | None = MEASUREMENT_STD_DEG

    def correction(self, period: float, measurement_std: float) -> RateFilter:
        """The Kalman filter (:func:`kalman`, order 2, or 3 with the disturbance) whose gains the
        observer corrects with; its answer to angle noise is the observer's, about the model."""
        order = 3 if self.disturbance == "acceleration" else 2
        return kalman(period, _measurement_std(self, measurement_std), self.process_std, order)

    def gains(self, period: float, measurement_std: float) -> tuple[float, float, float]:
        """(L_q, L_v, L_a): the correction's gains (1, 1/s, 1/s²; L_a = 0 without the disturbance)."""
        gain = self.correction(period, measurement_std).b
        return float(gain[0]), float(gain[1]), float(gain[2])


def passthrough(period: float, noise: RateFilter | None = None) -> RateFilter:
    """q̇̂ = x₀, the estimate handed in before each tick (by the loop's observer), which answers
    angle noise as ``noise`` does; a reset starts x₀ at the assumed rate."""
    return dataclasses.replace(_filter(period, [[0.0]], [0.0], [1.0], 0.0, [0.0], [1.0]), noise=noise)


RateConfig = DifferenceRate | LowpassRate | KalmanRate | ObserverRate


@dataclasses.dataclass(frozen=True)
class RateEstimatorType:
    """A registered estimator: its config model, ``build(config, period, measurement_std)``, and
    an ``example`` entry that the registry's contract test builds."""

    name: str
    config: type[Strict]
    build: Callable[[Any, float, float], RateFilter]
    example: dict[str, Any]
    model_based: bool = False
    """The estimate comes from the loop's observer (``config.gains``), which the filter passes on."""


RATE_ESTIMATORS: Registry[RateEstimatorType] = Registry("rate estimator")


def register_rate_estimator(
    name: str,
    config: type[Strict],
    build: Callable[[Any, float, float], RateFilter],
    example: dict[str, Any],
    model_based: bool = False,
) -> RateEstimatorType:
    """Register estimator ``name``; ``config.kind`` must be ``Literal[name]``."""
    if typing.get_args(config.model_fields["kind"].annotation) != (name,):
        raise ValueError(f"rate estimator {name!r}: {config.__name__}.kind must be Literal[{name!r}]")
    return RATE_ESTIMATORS.register(name, RateEstimatorType(name, config, build, example, model_based))


def validate_rate(value: Any) -> Strict:
    """A ``sensor.rate`` entry validated with the model its ``kind`` names."""
    if isinstance(value, Strict):
        return value
    if not isinstance(value, dict) or "kind" not in value:
        raise ValueError(f"sensor.rate needs a 'kind', one of: {RATE_ESTIMATORS.listing()}")
    return RATE_ESTIMATORS.resolve(value["kind"]).config.model_validate(value)


def rate_filter(config: Any, period: float, measurement_std: float) -> RateFilter:
    """The filter a ``sensor.rate`` entry gives at control period ``period`` (s), for angle noise
    of std ``measurement_std`` (rad: the encoder's noise and quantisation).

    Parameters
    ----------
    config
        The ``sensor.rate`` entry (its model).
    period
        The control period, s.
    measurement_std
        σ of the measured angle's error, rad.
    """
    return RATE_ESTIMATORS.resolve(config.kind).build(config, period, measurement_std)


def _kalman(config: KalmanRate, period: float, measurement_std: float) -> RateFilter:
    order = 2 if config.model == "constant_velocity" else 3
    return kalman(period, _measurement_std(config, measurement_std), config.process_std, order)


register_rate_estimator(
    "difference", DifferenceRate, lambda config, period, std: difference(period), {"kind": "difference"}
)
register_rate_estimator(
    "lowpass",
    LowpassRate,
    lambda config, period, std: lowpass(period, config.cutoff_hz),
    {"kind": "lowpass", "cutoff_hz": 10.0},
)
register_rate_estimator(
    "kalman", KalmanRate, _kalman, {"kind": "kalman", "model": "constant_acceleration", "process_std": 10.0}
)
register_rate_estimator(
    "observer",
    ObserverRate,
    lambda config, period, std: passthrough(period, config.correction(period, std)),
    {"kind": "observer", "disturbance": "acceleration", "process_std": 3.0},
    model_based=True,
)

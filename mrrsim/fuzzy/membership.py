"""Type-1 membership functions with analytic input derivatives.

Every function is a frozen dataclass whose parameters are float arrays that broadcast against
the input, so one object can stand for a *bank* of sets: ``Gaussian(mean=[-1, 0, 1],
sigma=0.5)(x[..., None])`` evaluates three sets at once with shape ``(..., 3)``. Banks of the
same class are concatenated with :meth:`MembershipFunction.stack`, which is how a rule base
evaluates all of its antecedents in one vectorised call.

Each class gives ``μ(x)`` and ``∂μ/∂x`` (Chapter 5's sensitivity analysis needs the latter,
(5.19)–(5.20)). ``height`` scales the whole function; a height below 1 gives the lower
membership function of a triangular or trapezoidal footprint of uncertainty.
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar, Self, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
#: Floats per set in :meth:`MembershipFunction.kernel_parameters` (the widest, SectorWeight's, has 8).
KERNEL_WIDTH = 8
#: Inputs of at most this many values get their parameters broadcast once (see Trapezoidal).
_BROADCAST_ONCE = 4096


class MembershipFunction:
    """Base class: subclasses are frozen dataclasses whose fields are all parameters."""

    #: Fields that ``__post_init__`` turns into broadcast float arrays.
    _fields: ClassVar[tuple[str, ...]] = ()
    #: The class's code in the compiled membership (:func:`mrrsim.fuzzy.kernels.membership`).
    kernel_code: ClassVar[int]
    #: Its name there: numba's constant in :mod:`mrrsim.fuzzy.kernels` and the C export's ``MF_<name>``.
    kernel_name: ClassVar[str]
    #: The attributes that kernel reads, in its order (the fields unless a class says otherwise).
    _kernel_fields: ClassVar[tuple[str, ...] | None] = None

    def kernel_parameters(self) -> FloatArray:
        """The bank's parameters as the compiled membership reads them: shape (..., :data:`KERNEL_WIDTH`),
        the bank's own shape first, zero-padded."""
        names = self._fields if self._kernel_fields is None else self._kernel_fields
        values = np.broadcast_arrays(*(np.asarray(getattr(self, name), dtype=float) for name in names))
        out = np.zeros(values[0].shape + (KERNEL_WIDTH,))
        for k, value in enumerate(values):
            out[..., k] = value
        return out

    def _init_arrays(self) -> None:
        values = np.broadcast_arrays(*(np.asarray(getattr(self, f), dtype=float) for f in self._fields))
        for name, value in zip(self._fields, values):
            if np.any(np.isnan(value)):
                raise ValueError(f"{type(self).__name__}.{name} must not be NaN, got {value}")
            object.__setattr__(self, name, value.copy())
        height = getattr(self, "height")
        if np.any(~((height > 0) & (height <= 1))):
            raise ValueError(f"{type(self).__name__}.height must lie in (0, 1], got {height}")

    def __call__(self, x: ArrayLike) -> FloatArray:
        raise NotImplementedError

    def derivative(self, x: ArrayLike) -> FloatArray:
        """∂μ/∂x, same shape as ``μ(x)``.

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        raise NotImplementedError

    def second_derivative(self, x: ArrayLike) -> FloatArray:
        """∂²μ/∂x² (where it exists; 0 at kinks), for the second-order sensitivity of Appendix C.2.

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        raise NotImplementedError

    def breakpoints(self) -> FloatArray:
        """Finite characteristic points (feet, shoulders, means ± widths), for checking FOUs."""
        raise NotImplementedError

    def interval(self, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """A type-1 set seen as an IT2 set with no footprint: lower = upper = μ(x).

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        mu = self(x)
        return mu, mu

    @property
    def size(self) -> int:
        """Number of sets in this bank."""
        return int(np.size(getattr(self, self._fields[0])))

    @classmethod
    def stack(cls, banks: Sequence[Self]) -> Self:
        """One bank holding the sets of ``banks`` (all of this class), flattened in order.

        Parameters
        ----------
        banks
            Banks of this class, in order.
        """
        if not banks or any(type(b) is not cls for b in banks):
            raise TypeError(f"{cls.__name__}.stack needs a non-empty list of {cls.__name__}")
        return cls(**{f: np.concatenate([np.ravel(getattr(b, f)) for b in banks]) for f in cls._fields})


class _GaussianProfile(MembershipFunction):
    """h·exp(−z²/2) with z = d(x)/σ, for a signed distance d that each subclass defines."""

    sigma: FloatArray
    height: FloatArray

    def _signed_distance(self, x: FloatArray) -> FloatArray:
        raise NotImplementedError

    def __call__(self, x: ArrayLike) -> FloatArray:
        z = self._signed_distance(np.asarray(x, dtype=float)) / self.sigma
        return self.height * np.exp(-0.5 * z * z)

    def derivative(self, x: ArrayLike) -> FloatArray:
        z = self._signed_distance(np.asarray(x, dtype=float)) / self.sigma
        return -self.height * np.exp(-0.5 * z * z) * z / self.sigma

    def _distance_slope(self, x: FloatArray) -> FloatArray:
        """∂d/∂x: 1 where the distance moves with x (everywhere, for a plain Gaussian)."""
        return np.ones_like(x)

    def second_derivative(self, x: ArrayLike) -> FloatArray:
        x = np.asarray(x, dtype=float)
        z = self._signed_distance(x) / self.sigma
        slope = self._distance_slope(x)
        return self.height * np.exp(-0.5 * z * z) * (z * z - 1.0) * slope * slope / (self.sigma * self.sigma)


@dataclasses.dataclass(frozen=True, eq=False)
class Gaussian(_GaussianProfile):
    """μ(x) = h·exp(−(x − c)² / (2σ²)), the Gaussian of Chapter 5 (σ in the input's units).

    Parameters
    ----------
    mean
        c, the centre.
    sigma
        σ > 0, the width, in the input's units.
    height
        h, the peak height (1: normal).
    """

    mean: ArrayLike
    sigma: ArrayLike
    height: ArrayLike = 1.0
    _fields: ClassVar[tuple[str, ...]] = ("mean", "sigma", "height")
    kernel_code: ClassVar[int] = 1
    kernel_name: ClassVar[str] = "GAUSSIAN"

    def __post_init__(self) -> None:
        self._init_arrays()
        if np.any(~(self.sigma > 0)) or np.any(~np.isfinite(self.sigma)):
            raise ValueError(f"Gaussian.sigma must be finite and > 0, got {self.sigma}")

    def _signed_distance(self, x: FloatArray) -> FloatArray:
        return x - self.mean

    def breakpoints(self) -> FloatArray:
        return np.concatenate([np.ravel(self.mean + k * self.sigma) for k in (-3, -1, 0, 1, 3)])


@dataclasses.dataclass(frozen=True, eq=False)
class Trapezoidal(MembershipFunction):
    """Trapezoid with feet ``a``, ``d`` and shoulders ``b``, ``c``: 0 outside (a, d), h on [b, c].

    ``a = b = -inf`` gives a left shoulder (h for every x ≤ c) and ``c = d = +inf`` a right
    shoulder. Otherwise ``a < b ≤ c < d``. At a corner the derivative is that of the edge
    that ``min(rise, fall)`` selects there (one of the one-sided derivatives).

    Parameters
    ----------
    a, d
        The feet (±inf for a shoulder).
    b, c
        The shoulders, a < b ≤ c < d.
    height
        h, the peak height (1: normal).
    """

    a: ArrayLike
    b: ArrayLike
    c: ArrayLike
    d: ArrayLike
    height: ArrayLike = 1.0
    _fields: ClassVar[tuple[str, ...]] = ("a", "b", "c", "d", "height")
    kernel_code: ClassVar[int] = 0
    kernel_name: ClassVar[str] = "TRAPEZOID"
    _kernel_fields: ClassVar[tuple[str, ...]] = ("_inv_rise", "_rise_offset", "_inv_fall", "_fall_offset", "height")

    def __post_init__(self) -> None:
        self._init_arrays()
        a, b, c, d = self.a, self.b, self.c, self.d
        left, right = np.isneginf(a), np.isposinf(d)
        ok = (left == np.isneginf(b)) & (right == np.isposinf(c)) & ~(left & right) & (b <= c)
        ok &= left | (np.isfinite(a) & np.isfinite(b) & (a < b))
        ok &= right | (np.isfinite(c) & np.isfinite(d) & (c < d))
        if not np.all(ok):
            raise ValueError(
                "Trapezoidal needs a < b <= c < d, with a = b = -inf for a left shoulder or "
                f"c = d = +inf for a right shoulder; got a={a}, b={b}, c={c}, d={d}"
            )
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_rise = np.where(left, 0.0, 1.0 / (b - a))
            inv_fall = np.where(right, 0.0, 1.0 / (d - c))
            # rise = x·inv_rise + rise_offset; a shoulder's edge is the constant 1.
            object.__setattr__(self, "_inv_rise", inv_rise)
            object.__setattr__(self, "_rise_offset", np.where(left, 1.0, -a * inv_rise))
            object.__setattr__(self, "_inv_fall", inv_fall)
            object.__setattr__(self, "_fall_offset", np.where(right, 1.0, d * inv_fall))
        object.__setattr__(self, "_unit_height", bool(np.all(self.height == 1.0)))
        object.__setattr__(self, "_edge_cache", (None, ()))

    def _edge_parameters(self, shape: tuple[int, ...]) -> tuple[tuple[int, ...], tuple[FloatArray, ...]]:
        """The output shape for inputs of ``shape``, and (1/rise, rise offset, 1/fall, fall offset).
        For the small inputs of a controller tick (at most ``_BROADCAST_ONCE`` values) both are
        kept for the last shape seen, the parameters broadcast to it and contiguous: NumPy's
        broadcasting costs a small array more than the arithmetic."""
        cached_shape, cached = self._edge_cache
        if cached_shape == shape:
            return cached
        parameters = (self._inv_rise, self._rise_offset, self._inv_fall, self._fall_offset)
        full = np.broadcast_shapes(shape, self._inv_rise.shape)
        if math.prod(full) > _BROADCAST_ONCE:
            return full, parameters
        cached = full, tuple(np.broadcast_to(p, full).copy() for p in parameters)
        object.__setattr__(self, "_edge_cache", (shape, cached))
        return cached

    def _edges(self, x: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The rising and falling edges x/(b − a) − a/(b − a) and d/(d − c) − x/(d − c), new arrays."""
        x = np.asarray(x, dtype=float)
        full, (inv_rise, rise_offset, inv_fall, fall_offset) = self._edge_parameters(x.shape)
        rise = np.multiply(x, inv_rise, out=np.empty(full))
        rise += rise_offset
        fall = np.multiply(x, inv_fall, out=np.empty(full))
        return rise, np.subtract(fall_offset, fall, out=fall)

    def __call__(self, x: ArrayLike) -> FloatArray:
        rise, fall = self._edges(x)
        mu = np.minimum(rise, fall, out=rise)
        np.maximum(np.minimum(mu, 1.0, out=mu), 0.0, out=mu)
        return mu if self._unit_height else self.height * mu

    def derivative(self, x: ArrayLike) -> FloatArray:
        rise, fall = self._edges(x)
        t = np.minimum(rise, fall)
        slope = np.where(rise <= fall, self._inv_rise, -self._inv_fall)
        return self.height * np.where((t > 0) & (t < 1), slope, 0.0)

    def second_derivative(self, x: ArrayLike) -> FloatArray:
        """0: piecewise linear.

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        return np.zeros(np.broadcast_shapes(np.shape(np.asarray(x, dtype=float)), np.shape(self.height)))

    def breakpoints(self) -> FloatArray:
        p = np.concatenate([np.ravel(v) for v in (self.a, self.b, self.c, self.d)])
        return p[np.isfinite(p)]


def triangular(a: ArrayLike, b: ArrayLike, c: ArrayLike, height: ArrayLike = 1.0) -> Trapezoidal:
    """Triangle with feet ``a``, ``c`` and peak ``b`` (a trapezoid whose shoulders meet).

    Parameters
    ----------
    a, c
        The feet.
    b
        The peak, a < b < c.
    height
        h, the peak height (1: normal).
    """
    return Trapezoidal(a, b, b, c, height)


@dataclasses.dataclass(frozen=True, eq=False)
class SectorWeight(MembershipFunction):
    """The weight of the lower sector in an exact sector model of a saturating piecewise-linear
    nonlinearity g (slope ``inner`` on |x| ≤ ``corner``, ``outer`` beyond, through 0): with
    φ(x) = g(x)/x, m(x) = clip((G₂ − φ(x))/(G₂ − G₁), 0, 1) for the sector slopes G₁ = ``low``
    and G₂ = ``high``, and μ(x) = clip(m(x) + ``shift``, 0, 1), or 1 − that with ``complement``
    = 1 (the other sector's weight). A ``shift`` of ∓s gives an IT2 pair's lower and upper
    functions, as Chua's circuit in case d of Sec. 3.5 uses them (M1, M2 of Fig. 3.13).

    Outside the corner φ = outer + (inner − outer)·corner/|x|, so m′ = B·sign(x)/x² and
    m″ = −2B/|x|³ with B = (inner − outer)·corner/(G₂ − G₁); inside, and where a clip binds,
    both are 0. ``height`` scales the whole function, as for every set.

    Parameters
    ----------
    inner
        g's slope on |x| ≤ corner.
    outer
        g's slope beyond the corner.
    corner
        Where the slope changes, > 0.
    low, high
        The sector slopes G₁ < G₂.
    shift
        Added to m(x) before clipping.
    complement
        1: the other sector's weight, 1 − μ; 0: this one's.
    height
        h, the peak height (1: normal).
    """

    inner: ArrayLike
    outer: ArrayLike
    corner: ArrayLike
    low: ArrayLike
    high: ArrayLike
    shift: ArrayLike = 0.0
    complement: ArrayLike = 0.0
    height: ArrayLike = 1.0
    _fields: ClassVar[tuple[str, ...]] = ("inner", "outer", "corner", "low", "high", "shift", "complement", "height")
    kernel_code: ClassVar[int] = 6
    kernel_name: ClassVar[str] = "SECTOR"

    def __post_init__(self) -> None:
        self._init_arrays()
        if (
            np.any(~(self.corner > 0))
            or np.any(self.low == self.high)
            or np.any((self.complement != 0) & (self.complement != 1))
        ):
            raise ValueError(
                f"SectorWeight needs corner > 0, low != high and complement 0 or 1; got corner={self.corner}, "
                f"low={self.low}, high={self.high}, complement={self.complement}"
            )

    def _sector(self, x: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """m(x) unclipped, |x| and whether |x| is past the corner."""
        x = np.asarray(x, dtype=float)
        r = np.abs(x)
        outside = r >= self.corner
        g = np.where(outside, self.outer * x + np.sign(x) * (self.inner - self.outer) * self.corner, self.inner * x)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(r < 1e-12, self.inner, g / x)  # φ = g(x)/x, its limit at 0
        return (self.high - ratio) / (self.high - self.low), r, outside

    def __call__(self, x: ArrayLike) -> FloatArray:
        m, _, _ = self._sector(x)
        mu = np.clip(np.clip(m, 0.0, 1.0) + self.shift, 0.0, 1.0)
        return self.height * np.where(self.complement == 1, 1.0 - mu, mu)

    def _active(self, x: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """B, |x|, and where neither clip binds and |x| is past the corner (the derivatives live there)."""
        m, r, outside = self._sector(x)
        shifted = m + self.shift
        active = outside & (m > 0) & (m < 1) & (shifted > 0) & (shifted < 1)
        b = (self.inner - self.outer) * self.corner / (self.high - self.low)
        sign = np.where(self.complement == 1, -1.0, 1.0)
        return self.height * sign * b, r, active

    def derivative(self, x: ArrayLike) -> FloatArray:
        b, r, active = self._active(x)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(active, b * np.sign(np.asarray(x, dtype=float)) / (r * r), 0.0)

    def second_derivative(self, x: ArrayLike) -> FloatArray:
        b, r, active = self._active(x)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(active, -2.0 * b / (r * r * r), 0.0)

    def breakpoints(self) -> FloatArray:
        """±corner, 0, and ± every radius past the corner where m or m + shift reaches 0 or 1."""
        a = (self.high - self.outer) / (self.high - self.low)
        b = (self.inner - self.outer) * self.corner / (self.high - self.low)
        points = [np.zeros(1), np.ravel(self.corner), -np.ravel(self.corner)]
        for level in (0.0, 1.0, -self.shift, 1.0 - self.shift):
            with np.errstate(divide="ignore", invalid="ignore"):
                radius = np.ravel(b / (a - level))  # m(r) = a − b/r = level
            radius = radius[np.isfinite(radius) & (radius > np.min(self.corner))]
            points += [radius, -radius]
        return np.concatenate(points)


@dataclasses.dataclass(frozen=True, eq=False)
class VShape(MembershipFunction):
    """μ(x) = h·min(1, |x − c|/w): "about ±w" around ``center`` c, the complement 1 − μ of the
    triangle ``triangular(c − w, c, c + w)`` (h = 1), as the pendulum and car cases of Sec. 3.5
    pair them. At x = c the derivative is taken as 0 (the two one-sided ones are ±h/w).

    Parameters
    ----------
    center
        c, where μ = 0.
    half_width
        w > 0: μ reaches h at |x − c| = w.
    height
        h, the peak height (1: normal).
    """

    center: ArrayLike
    half_width: ArrayLike
    height: ArrayLike = 1.0
    _fields: ClassVar[tuple[str, ...]] = ("center", "half_width", "height")
    kernel_code: ClassVar[int] = 5
    kernel_name: ClassVar[str] = "V_SHAPE"

    def __post_init__(self) -> None:
        self._init_arrays()
        if np.any(~(self.half_width > 0)) or np.any(~np.isfinite(self.half_width)):
            raise ValueError(f"VShape.half_width must be finite and > 0, got {self.half_width}")

    def __call__(self, x: ArrayLike) -> FloatArray:
        distance = np.abs(np.asarray(x, dtype=float) - self.center)
        return self.height * np.minimum(1.0, distance / self.half_width)

    def derivative(self, x: ArrayLike) -> FloatArray:
        offset = np.asarray(x, dtype=float) - self.center
        inside = np.abs(offset) < self.half_width
        return self.height * np.where(inside, np.sign(offset) / self.half_width, 0.0)

    def second_derivative(self, x: ArrayLike) -> FloatArray:
        """0: piecewise linear.

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        return np.zeros(np.broadcast_shapes(np.shape(np.asarray(x, dtype=float)), np.shape(self.center)))

    def breakpoints(self) -> FloatArray:
        c, w = np.ravel(self.center), np.ravel(self.half_width)
        return np.concatenate([c - w, c, c + w])


@dataclasses.dataclass(frozen=True, eq=False)
class GeneralizedBell(MembershipFunction):
    """μ(x) = h / (1 + |(x − c)/a|^(2b)), with width ``a`` > 0 and slope ``b`` > 0.

    For b < 1/2 the function has a cusp at x = c; the derivative returned there is 0.

    Parameters
    ----------
    a
        The width a > 0.
    b
        The slope b > 0.
    c
        The centre c.
    height
        h, the peak height (1: normal).
    """

    a: ArrayLike
    b: ArrayLike
    c: ArrayLike
    height: ArrayLike = 1.0
    _fields: ClassVar[tuple[str, ...]] = ("a", "b", "c", "height")
    kernel_code: ClassVar[int] = 4
    kernel_name: ClassVar[str] = "BELL"

    def __post_init__(self) -> None:
        self._init_arrays()
        for name in ("a", "b"):
            v = getattr(self, name)
            if np.any(~(v > 0)) or np.any(~np.isfinite(v)):
                raise ValueError(f"GeneralizedBell.{name} must be finite and > 0, got {v}")
        if not np.all(np.isfinite(self.c)):
            raise ValueError(f"GeneralizedBell.c must be finite, got {self.c}")

    def __call__(self, x: ArrayLike) -> FloatArray:
        z = np.abs((np.asarray(x, dtype=float) - self.c) / self.a)
        return self.height / (1.0 + z ** (2.0 * self.b))

    def derivative(self, x: ArrayLike) -> FloatArray:
        u = (np.asarray(x, dtype=float) - self.c) / self.a
        z = np.abs(u)
        p = z ** (2.0 * self.b)
        with np.errstate(divide="ignore", invalid="ignore"):
            dp = np.where(z > 0, 2.0 * self.b * p / np.where(z > 0, u, 1.0), 0.0)
        return -self.height * dp / (self.a * (1.0 + p) ** 2)

    def second_derivative(self, x: ArrayLike) -> FloatArray:
        """μ = h/(1 + p), p = |u|^{2b}: μ″ = h(2p′²/(1 + p)³ − p″/(1 + p)²), p′ and p″ in x.

        Parameters
        ----------
        x
            Inputs, any shape.
        """
        u = (np.asarray(x, dtype=float) - self.c) / self.a
        z = np.abs(u)
        p = z ** (2.0 * self.b)
        with np.errstate(divide="ignore", invalid="ignore"):
            dp = np.where(z > 0, 2.0 * self.b * p / np.where(z > 0, u, 1.0), 0.0) / self.a
            ddp = (
                np.where(z > 0, 2.0 * self.b * (2.0 * self.b - 1.0) * p / np.where(z > 0, z * z, 1.0), 0.0) / self.a**2
            )
        return self.height * (2.0 * dp * dp / (1.0 + p) ** 3 - ddp / (1.0 + p) ** 2)

    def breakpoints(self) -> FloatArray:
        return np.concatenate([np.ravel(self.c + k * self.a) for k in (-3, -1, 0, 1, 3)])


@dataclasses.dataclass(frozen=True, eq=False)
class _UncertainMeanBound(_GaussianProfile):
    """A bound of the Gaussian with fixed σ and mean uncertain in [left_mean, right_mean]."""

    left_mean: ArrayLike
    right_mean: ArrayLike
    sigma: ArrayLike
    height: ArrayLike = 1.0
    _fields: ClassVar[tuple[str, ...]] = ("left_mean", "right_mean", "sigma", "height")

    def __post_init__(self) -> None:
        self._init_arrays()
        name = type(self).__name__
        if not (np.all(np.isfinite(self.left_mean)) and np.all(np.isfinite(self.right_mean))):
            raise ValueError(f"{name} means must be finite")
        if np.any(self.left_mean > self.right_mean):
            raise ValueError(f"{name} needs left_mean <= right_mean, got {self.left_mean} > {self.right_mean}")
        if np.any(~(self.sigma > 0)) or np.any(~np.isfinite(self.sigma)):
            raise ValueError(f"{name}.sigma must be finite and > 0, got {self.sigma}")

    def breakpoints(self) -> FloatArray:
        return np.concatenate(
            [np.ravel(self.left_mean + k * self.sigma) for k in (-3, -1, 0)]
            + [np.ravel(self.right_mean + k * self.sigma) for k in (0, 1, 3)]
        )


@dataclasses.dataclass(frozen=True, eq=False)
class GaussianPlateau(_UncertainMeanBound):
    """h·exp(−d²/(2σ²)) with d the distance from x to [left_mean, right_mean].

    The upper membership function of a Gaussian whose mean is uncertain in that interval
    (1 on the interval, a Gaussian flank on either side).

    Parameters
    ----------
    left_mean, right_mean
        The plateau, the interval of the uncertain mean.
    sigma
        σ > 0 of the flanks.
    height
        h, the peak height (1: normal).
    """

    kernel_code: ClassVar[int] = 2
    kernel_name: ClassVar[str] = "PLATEAU"

    def _signed_distance(self, x: FloatArray) -> FloatArray:
        return np.minimum(x - self.left_mean, 0.0) + np.maximum(x - self.right_mean, 0.0)

    def _distance_slope(self, x: FloatArray) -> FloatArray:
        return ((x < self.left_mean) | (x > self.right_mean)).astype(float)


@dataclasses.dataclass(frozen=True, eq=False)
class GaussianFarthestMean(_UncertainMeanBound):
    """h·exp(−d²/(2σ²)) with d the distance from x to the farther of the two means.

    The lower membership function of a Gaussian whose mean is uncertain in
    [left_mean, right_mean]: the minimum of the two extreme Gaussians.

    Parameters
    ----------
    left_mean, right_mean
        The interval of the uncertain mean.
    sigma
        σ > 0.
    height
        h, the peak height (1: normal).
    """

    kernel_code: ClassVar[int] = 3
    kernel_name: ClassVar[str] = "FARTHEST"

    def _signed_distance(self, x: FloatArray) -> FloatArray:
        midpoint = 0.5 * (self.left_mean + self.right_mean)
        return np.where(x < midpoint, x - self.right_mean, x - self.left_mean)


def kernel_codes() -> dict[str, int]:
    """Every membership class's kernel code by its kernel name (``{"TRAPEZOID": 0, …}``): what the
    numba kernels branch on and the C export defines as ``MF_<name>``; each class keeps its own."""
    classes, todo = [], [MembershipFunction]
    while todo:
        cls = todo.pop()
        todo += cls.__subclasses__()
        classes += [cls] if "kernel_code" in vars(cls) else []
    found = {cls.kernel_name: cls.kernel_code for cls in classes}
    if len(found) != len(classes) or len(set(found.values())) != len(found):
        raise ValueError(f"two membership classes share a kernel name or code: {found}")
    return dict(sorted(found.items(), key=lambda item: item[1]))


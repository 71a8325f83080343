"""The compensator u_e of (4.22): an RBF network for f₂ = V_m(q, q̇)(q̇_d + Λe) (4.32)–(4.34), adapted online.

The thesis names an RBF network ([150], Sec. 4.4.1) and omits it from its experiments; it gives
no structure. mrrsim's choice, and why:

- **What f₂ is.** With V_m in the Christoffel form (the one for which Ṁ − 2V_m is skew, the
  property the UUB proof uses), f₂,k = Σᵢⱼ cᵢⱼₖ(q) q̇ᵢ wⱼ with w = q̇_d + Λe, cᵢⱼₖ = cⱼᵢₖ, and
  cᵢⱼₖ built from ∂M/∂q. For a fixed base, M(q) does not depend on the first joint's angle (the
  arm's kinetic energy is the same turned about the first axis), so f₂ depends on q₂ … q_J only,
  linearly on q̇ and linearly on w.
- **The basis.** Gaussian RBFs φ_c over those configuration angles, times the symmetrised
  products of q̇ and w: ψ = φ(q₂ … q_J) ⊗ s(q̇, w), sᵢⱼ = q̇ᵢwⱼ + q̇ⱼwᵢ (i < j), sᵢᵢ = q̇ᵢwᵢ.
  This is the RBF approximation of each entry of V_m over the configuration of Ge, Lee & Harris
  (*Adaptive Neural Network Control of Robotic Manipulators*, 1998, Ch. 4), with the linearity
  in q̇ and w built in rather than learnt, so that J(J+1)/2 products replace Gaussians over 2J
  more dimensions.
- **The centres.** ``centres`` per configuration joint, evenly around its full turn (a grid over
  q₂ … q_J for J > 2), with the circular Gaussian φ_c(q) = Πⱼ exp(−(1 − cos(qⱼ − cⱼ))/σ²),
  σ = ``width`` (rad; the spacing 2π/centres by default): periodic like the dynamics, and
  exp(−(q − c)²/2σ²) near c. 8 per joint (45° apart) fit the harmonics of sin qⱼ, sin 2qⱼ that
  V_m of a revolute arm has (the fit test measures ε_N); with J = 2 that is 8 × 3 = 24 features,
  J = 3: 64 × 6 = 384.
- **The output.** u_e = Ŵᵀψ, Ŵ of shape (features, J), starting at 0.
- **The tuning law.** Lewis, Jagannathan & Yeşildirek (*Neural Network Control of Robot
  Manipulators and Nonlinear Systems*, 1999, Sec. 4.2, the functional-link network's tuning with
  e-modification): Ŵ̇ = Γψrᵀ − νΓ‖r‖Ŵ, Γ = γI, in SI units: r = ė + Λ_SI·e (rad/s), the filtered
  error with the same Λ_SI as w. Any of the robust modifications of :mod:`mrrsim.control.robust`
  (σ, ν, projection on ‖Ŵ‖_F ≤ M, a dead zone on r per joint) applies, around Ŵ₀ = 0; integrated
  over each control period by explicit Euler like the fuzzy law.

Λ_SI is its own parameter: mrrsim's fuzzy Λ acts on the normalised e_n, ė_n
(:mod:`mrrsim.control.fuzzy_pd`); by default (the controller config) Λ_SI = Kp/Kd, the PD's
own filtered error (Kp·e + Kd·ė = Kd(ė + (Kp/Kd)e)), as :mod:`mrrsim.stability.uub` reads K_PD
and Λ.
"""

from __future__ import annotations

import itertools
import math
import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field, model_validator

from mrrsim.control.laws import FloatArray
from mrrsim.control.robust import (
    EModification,
    RobustConfig,
    active,
    as_list,
    kinds,
    noise_band,
    robust_parameters,
    sized,
    unsized,
)
from mrrsim.control.schema import PerJoint, Sensing, Strict, TuningConfig, per_joint
from mrrsim.control.workspace import broadcast_rows


GAIN = 0.1
"""γ by default (docs/guide/compensator.md says how it was chosen)."""
NU = 0.1
"""ν of the default e-modification."""


class RBFBasis:
    """ψ(q, q̇, w): circular Gaussians over the configuration joints times the products sᵢⱼ(q̇, w).

    A one-joint robot has no configuration joint: one constant φ = 1.

    Parameters
    ----------
    n_joints
        J, the robot's joints.
    centres
        Gaussians per configuration joint (joints 2 … J, 0-based 1 … J−1), evenly around the turn
        from 0.
    """

    def __init__(self, n_joints: int, centres: int = 8) -> None:
        if n_joints < 1 or centres < 1:
            raise ValueError(f"an RBF basis needs at least one joint and one centre, got {n_joints} and {centres}")
        self.n_joints = n_joints
        self.spacing = 2.0 * math.pi / centres
        grid = np.arange(centres) * self.spacing
        points = list(itertools.product(grid, repeat=n_joints - 1))  # one empty point for one joint
        self.centres = np.array(points, dtype=float).reshape(len(points), n_joints - 1)
        self._i, self._j = np.triu_indices(n_joints)
        self._cross = (self._i != self._j).astype(float)

    @property
    def pairs(self) -> int:
        """The products sᵢⱼ per centre: J(J+1)/2."""
        return self._i.size

    @property
    def n_centres(self) -> int:
        """C, the Gaussians of the basis (the product over the configuration joints)."""
        return self.centres.shape[0]

    @property
    def size(self) -> int:
        """Features per sample: centres × J(J+1)/2."""
        return self.n_centres * self.pairs

    def gaussians(self, q: FloatArray, width: ArrayLike) -> FloatArray:
        """φ_c(q) of shape (..., C) for angles q (..., J) in rad and σ (rad) broadcasting against (..., 1).

        Parameters
        ----------
        q
            Joint angles (..., J), rad.
        width
            σ, rad.
        """
        distance = 1.0 - np.cos(q[..., None, 1:] - self.centres)  # (..., C, J−1)
        return np.exp(-distance.sum(axis=-1) / np.square(width))

    def products(self, qd: FloatArray, w: FloatArray) -> FloatArray:
        """s(q̇, w) of shape (..., J(J+1)/2): q̇ᵢwⱼ + q̇ⱼwᵢ for i < j, q̇ᵢwᵢ for i = j (upper triangle, row-major).

        Parameters
        ----------
        qd
            Joint rates q̇ (..., J), rad/s.
        w
            w = q̇_d + Λ_SI·e (..., J), rad/s.
        """
        return qd[..., self._i] * w[..., self._j] + self._cross * qd[..., self._j] * w[..., self._i]

    def features(self, q: FloatArray, qd: FloatArray, w: FloatArray, width: ArrayLike) -> FloatArray:
        """ψ of shape (..., size): φ(q) ⊗ s(q̇, w), centre-major.

        Parameters
        ----------
        q
            Joint angles (..., J), rad.
        qd
            Joint rates (..., J), rad/s.
        w
            w = q̇_d + Λ_SI·e (..., J), rad/s.
        width
            σ, rad.
        """
        phi, s = self.gaussians(q, width), self.products(qd, w)
        return (phi[..., :, None] * s[..., None, :]).reshape(phi.shape[:-1] + (self.size,))

    def fit(
        self, q: FloatArray, qd: FloatArray, w: FloatArray, target: FloatArray, width: float | None = None
    ) -> tuple[FloatArray, FloatArray]:
        """Ŵ (size, J) by least squares of ψ(q, q̇, w)Ŵ ≈ target over N samples (each (N, J)), and the
        residual norms ‖target − ψŴ‖ per sample (N,): max of which is ε_N of (4.34) on those samples.

        Parameters
        ----------
        q, qd, w
            Angles, rates and w of N samples, each (N, J).
        target
            The torques to fit, (N, J), N·m.
        width
            σ, rad; None: the basis's spacing.
        """
        psi = self.features(q, qd, w, self.spacing if width is None else width)
        scale = np.linalg.norm(psi, axis=0)
        scale[scale == 0] = 1.0  # features that never fire (centres the samples do not reach)
        weights = np.linalg.lstsq(psi / scale, target, rcond=None)[0] / scale[:, None]
        return weights, np.linalg.norm(target - psi @ weights, axis=-1)


class RBFCompensator:
    """Rows of u_e = Ŵᵀψ(q, q̇, q̇_d + Λ_SI·e) with Ŵ adapted online; see the module docstring. It
    runs inside its fuzzy-PD law's kernel (:func:`mrrsim.control.kernels._compensate`), with its
    parameters and Ŵ in that law's workspace.

    Parameters
    ----------
    basis
        The basis ψ (:class:`RBFBasis`).
    gain
        γ of the adaptation gain Γ = γI, one value per row or one for all.
    lam
        Λ_SI of r = ė + Λ_SI·e, 1/s, broadcast to (rows, J).
    width
        σ of the Gaussians, rad, one value per row or one for all; None: the basis's spacing.
    sigma, nu, radius
        The tuning law's robust modifications (σ-modification, e-modification ν, and the projection
        radius on ‖Ŵ‖), one value per row or one for all; 0 (an infinite radius) turns each off.
    dead_zone
        δ, the dead zone on r, rad/s, broadcast to (rows, J).
    """

    def __init__(
        self,
        basis: RBFBasis,
        gain: ArrayLike,
        lam: ArrayLike,
        width: ArrayLike | None = None,
        sigma: ArrayLike = 0.0,
        nu: ArrayLike = 0.0,
        radius: ArrayLike = np.inf,
        dead_zone: ArrayLike = 0.0,
    ) -> None:
        self.basis = basis
        self.gain, self.sigma, self.nu = _column(gain), _column(sigma), _column(nu)
        self.width = _column(basis.spacing if width is None else width)
        self.radius = _column(radius)
        self.lam, self.dead_zone = np.asarray(lam, dtype=float), np.asarray(dead_zone, dtype=float)
        if np.any(self.gain <= 0) or np.any(self.width <= 0):
            raise ValueError("the compensator's gain and width must be > 0")
        if np.any(self.lam < 0) or np.any(self.sigma < 0) or np.any(self.nu < 0) or np.any(self.dead_zone < 0):
            raise ValueError("the compensator's lambda, sigma, nu and dead_zone must be >= 0")
        if np.any(self.radius <= 0):
            raise ValueError("the compensator's radius must be > 0")
        sizes = {len(v) for v in (self.gain, self.sigma, self.nu, self.width, self.radius)} - {1}
        if len(sizes) > 1:
            raise ValueError(f"the compensator's per-row values disagree on the number of rows: {sorted(sizes)}")
        self.rows = sizes.pop() if sizes else 1
        self.workspace = None
        """The fuzzy-PD law's workspace this compensator's parameters and Ŵ live in, after its reset."""

    @property
    def weights(self) -> FloatArray | None:
        """Ŵ (B, P, J) as the kernel adapts it, a view of the workspace; None before a reset."""
        return None if self.workspace is None else self.workspace.view("weights")

    def segments(self, batch: int, n_joints: int) -> tuple[dict[str, FloatArray], dict[str, int]]:
        """The compensator's segments of the fuzzy-PD workspace (:data:`~mrrsim.control.kernels.FUZZY`,
        Ŵ = 0) and its flags, for ``batch`` rows.

        Parameters
        ----------
        batch
            The batch's rows (runs) the law will compute.
        n_joints
            J, the joints per row.
        """
        if self.rows not in (1, batch):
            raise ValueError(f"a compensator of {self.rows} rows cannot run a batch of {batch}")
        if n_joints != self.basis.n_joints:
            raise ValueError(f"the compensator's basis is for {self.basis.n_joints} joints, not {n_joints}")
        per_row = {
            f"c_{k}": broadcast_rows(np.reshape(getattr(self, k), (-1,)), batch, ())
            for k in ("gain", "width", "sigma", "nu", "radius")
        }
        values = {
            "centres": self.basis.centres,
            **per_row,
            "c_lam": broadcast_rows(self.lam, batch, (n_joints,)),
            "c_dead_zone": broadcast_rows(self.dead_zone, batch, (n_joints,)),
            "weights": np.zeros((batch, self.basis.size, n_joints)),
        }
        leaks, projects, dead = active(self.sigma, self.nu, self.radius, self.dead_zone)
        flags = dict(
            features=self.basis.size, centres=self.basis.n_centres, pairs=self.basis.pairs,
            c_leaks=leaks, c_projects=projects, c_dead=dead,
        )  # fmt: skip
        return values, flags


def _column(value: ArrayLike) -> FloatArray:
    """One value per row (or one for all) as a (rows, 1) column, against (B, J)."""
    return np.asarray(value, dtype=float).reshape(-1, 1)


class CompensatorConfig(Strict):
    """u_e of (4.22): an RBF network for V_m(q, q̇)(q̇_d + Λe) (4.34), adapted online
    (:mod:`mrrsim.control.compensator`)."""

    centres: int = Field(8, ge=1, le=24, description="circular Gaussians per configuration joint (joints 2 … J)")
    width_deg: float | None = Field(
        None, gt=0, description="σ of the Gaussians, deg; null: their spacing, 360°/centres"
    )
    gain: float = Field(GAIN, gt=0, description="γ of Ŵ̇ = γ(ψrᵀ − …), SI (ψ in (rad/s)², r in rad/s, u_e in N·m)")
    lambda_si: PerJoint | None = Field(
        None, description="Λ_SI of w = q̇_d + Λ_SI·e and r = ė + Λ_SI·e, 1/s; null: Kp/Kd per joint"
    )
    robust: RobustConfig | list[RobustConfig] = Field(
        default_factory=lambda: EModification(kind="e_modification", nu=NU),
        description="robust modification of Ŵ's law (mrrsim.control.robust), around Ŵ₀ = 0; default: Lewis's "
        "e-modification",
    )

    @model_validator(mode="after")
    def _once(self) -> CompensatorConfig:
        kinds(self.robust)
        return self

    def lam(self, tuning: TuningConfig, n_joints: int, where: str) -> np.ndarray:
        """Λ_SI per joint, 1/s."""
        if self.lambda_si is not None:
            return per_joint(self.lambda_si, n_joints, f"{where}.lambda_si")
        kp, kd = (per_joint(getattr(tuning, k), n_joints, f"tuning.{k}") for k in ("kp", "kd"))
        if np.any(kd <= 0):
            raise ValueError(f"{where}: Λ_SI = Kp/Kd needs Kd > 0 on every joint; set lambda_si")
        return kp / kd

    def sensed(self, sensing: Sensing, tuning: TuningConfig, n_joints: int, where: str) -> CompensatorConfig:
        """A dead zone without a width gets ``sigmas`` standard deviations of r's (SI) sensor noise per joint."""
        if not unsized(self.robust):
            return self
        lam = self.lam(tuning, n_joints, where)
        band = [noise_band(*sensing, 1.0, 1.0, lam[j]) for j in range(n_joints)]
        return self.model_copy(update={"robust": sized(self.robust, band)})


def build_compensator(rows: list[tuple[CompensatorConfig, TuningConfig, str]], n_joints: int) -> RBFCompensator:
    """One compensator whose row b is rows[b] = (its config, the controller's tuning, the config key
    for errors); their ``centres`` must agree."""
    if len({c.centres for c, _, _ in rows}) != 1:
        raise ValueError("compensators of one law need the same number of centres")
    robust = [robust_parameters(as_list(c.robust), n_joints, f"{w}.robust") for c, _, w in rows]
    basis = RBFBasis(n_joints, rows[0][0].centres)
    return RBFCompensator(
        basis,
        gain=[c.gain for c, _, _ in rows],
        lam=np.array([c.lam(t, n_joints, w) for c, t, w in rows]),
        width=[basis.spacing if c.width_deg is None else math.radians(c.width_deg) for c, _, _ in rows],
        dead_zone=np.array([r["dead_zone"] for r in robust]),
        **{k: [r[k] for r in robust] for k in ("sigma", "nu", "radius")},
    )

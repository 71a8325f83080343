"""The fuzzy-PD controllers of Sec. 4.2–4.4 as config entries: ``fuzzy_fixed`` and ``fuzzy_varying``.

Both build rows of one :class:`~mrrsim.control.fuzzy_pd.FuzzyPD` law, so that fixed and
varying controllers of any sets, tuning, consequents and membership functions stack, as long as
they use one inference engine and compensators of one size (or none).
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, Literal, Optional, Sequence, Union

import numpy as np
from pydantic import Field, field_validator, model_validator
from typing_extensions import TypeAliasType

from mrrsim.control.compensator import CompensatorConfig, build_compensator
from mrrsim.control.fuzzy_pd import FuzzyPD
from mrrsim.control.registry import ControllerRow, register_controller
from mrrsim.control.robust import (
    NoRobustness,
    RobustConfig,
    as_list,
    kinds,
    noise_band,
    robust_parameters,
    sized,
    unsized,
)
from mrrsim.control.schema import ControllerConfig, PerJoint, Sensing, Strict, TuningConfig, per_joint
from mrrsim.fuzzy import ENGINES, IntervalSet, RuleBase, Trapezoidal, macvicar_whelan_rule_base, resolve_engine
from mrrsim.fuzzy.coverage import first_uncovered
from mrrsim.fuzzy.macvicar_whelan import A1, A2, TERM_NAMES

Corners = TypeAliasType("Corners", tuple[Optional[float], Optional[float], Optional[float], Optional[float]])
"""A trapezoid's a ≤ b ≤ c ≤ d on the normalised universe; null a, b: a left shoulder, null c, d: a right one."""


def _trapezoid(corners: Corners) -> Trapezoidal:
    a, b, c, d = corners
    low, high = -math.inf, math.inf
    return Trapezoidal(
        low if a is None else a, low if b is None else b, high if c is None else c, high if d is None else d
    )


class IntervalTerm(Strict):
    """An IT2 term: its lower and upper trapezoids (lower ≤ upper everywhere)."""

    lower: Corners
    upper: Corners


Term = TypeAliasType("Term", Union[Corners, IntervalTerm])


class MembershipConfig(Strict):
    """Each input's NB, ZE, PB sets on the normalised universe [-1, 1] (Fig. 4.1): a T1 term is a
    trapezoid's corners [a, b, c, d], an IT2 term its lower and upper trapezoids; null corners
    make a shoulder. Every point of [-1, 1] must fire at least one lower (or T1) set."""

    e: tuple[Term, Term, Term] = Field(description="sets of e_n: NB, ZE, PB")
    e_dot: tuple[Term, Term, Term] = Field(description="sets of ė_n: NB, ZE, PB")

    @model_validator(mode="after")
    def _sets(self) -> MembershipConfig:
        kinds = {isinstance(t, IntervalTerm) for t in (*self.e, *self.e_dot)}
        if len(kinds) > 1:
            raise ValueError("terms must be all T1 ([a, b, c, d]) or all IT2 ({lower, upper})")
        self.terms()  # the sets themselves check their corners and footprints
        return self

    @property
    def is_interval(self) -> bool:
        return isinstance(self.e[0], IntervalTerm)

    def terms(self) -> list[list[Trapezoidal | IntervalSet]]:
        """The sets per input, in rule-base order (e_n, ė_n)."""
        out = []
        for key, terms in (("e", self.e), ("e_dot", self.e_dot)):
            sets = []
            for k, term in enumerate(terms):
                where = f"{key}.{k} ({TERM_NAMES[k]})"
                try:
                    sets.append(
                        IntervalSet(_trapezoid(term.lower), _trapezoid(term.upper))
                        if isinstance(term, IntervalTerm)
                        else _trapezoid(term)
                    )
                except ValueError as err:
                    raise ValueError(f"{where}: {err}") from None
            lower = [s.lower if isinstance(s, IntervalSet) else s for s in sets]
            gap = first_uncovered(lower, -1.0, 1.0)
            if gap is not None:
                raise ValueError(f"{key}: no {'lower ' if self.is_interval else ''}set covers {key}_n = {gap:g}")
            out.append(sets)
        return out


class ConsequentsConfig(Strict):
    """Rule i's uⁱ = aⁱ₁e_n + aⁱ₂ė_n (4.1), rules numbered as in Sec. 4.2.3 (rules 1–3: e_n NB with ė_n
    NB, ZE, PB; 4–6 e_n ZE; 7–9 e_n PB); Table 4.2 by default. For a varying controller, Θ₀."""

    a1: list[float] = Field(
        default_factory=lambda: list(A1), min_length=9, max_length=9, description="aⁱ₁, weight of e_n"
    )
    a2: list[float] = Field(
        default_factory=lambda: list(A2), min_length=9, max_length=9, description="aⁱ₂, weight of ė_n"
    )


class FuzzyController(ControllerConfig):
    """What the fixed and varying fuzzy-PD controllers share: sets, engine, consequents."""

    sets: Literal["it2", "t1"] = Field(description="IT2 or T1 sets (Fig. 4.1)")
    engine: str = Field(
        "tsk5",
        description="inference engine of mrrsim.fuzzy.ENGINES (tsk5 = (4.7)); a varying controller needs one linear "
        "in the consequents (tsk1-5, nie_tan, t1)",
    )
    engine_params: dict[str, float] = Field(
        default_factory=dict,
        description="the engine's parameters other than m, n (which come from tuning), e.g. {q: 0.5}",
    )
    consequents: ConsequentsConfig = Field(default_factory=ConsequentsConfig, description="Table 4.2 by default")
    membership: MembershipConfig | None = Field(
        None,
        description="the sets; null: Fig. 4.1's partition with tuning.fou_half_width (mrrsim.fuzzy.macvicar_whelan)",
    )
    compensator: CompensatorConfig | None = Field(
        None,
        description="the RBF compensator u_e of (4.22) (mrrsim.control.compensator); null: omitted, as in the "
        "thesis's experiments",
    )

    @field_validator("engine")
    @classmethod
    def _known_engine(cls, engine: str) -> str:
        resolve_engine(engine)
        return engine

    @model_validator(mode="after")
    def _consistent(self) -> FuzzyController:
        spec = ENGINES[self.engine]
        wanted = sorted(set(spec.params) - {"m", "n"})
        if sorted(self.engine_params) != wanted:
            raise ValueError(f"engine_params: engine {self.engine!r} takes {wanted}, got {sorted(self.engine_params)}")
        if spec.type1_only and self.sets != "t1":
            raise ValueError(f"engine: {self.engine!r} is the T1 weighted average and needs sets: t1")
        if self.membership is not None and self.membership.is_interval != (self.sets == "it2"):
            raise ValueError(f"membership: the terms must be {self.sets.upper()} sets, as sets: {self.sets} says")
        return self

    @property
    def effort_group(self) -> str | None:
        return self.sets.upper()

    @property
    def compensated(self) -> bool:
        return self.compensator is not None

    def sensed(self, sensing: Sensing, tuning: TuningConfig, n_joints: int) -> FuzzyController:
        """The compensator's dead zone without a width sized from the run's sensor."""
        if self.compensator is None:
            return self
        where = f"controllers[{self.name}].compensator"
        return self.model_copy(update={"compensator": self.compensator.sensed(sensing, tuning, n_joints, where)})

    def rule_base(self, tuning: TuningConfig) -> RuleBase:
        """The 9-rule base of Tables 4.1–4.2 with this controller's sets and consequents."""
        terms = None if self.membership is None else self.membership.terms()
        c = self.consequents
        return macvicar_whelan_rule_base(self.sets, fou=tuning.fou_half_width, a1=c.a1, a2=c.a2, terms=terms)

    def adaptation(self, n_joints: int) -> tuple[str, np.ndarray, bool]:
        """(law, Λ, shared Θ) of the adaptation: none for a fixed controller."""
        return "none", np.zeros(n_joints), False

    def robustness(self, n_joints: int) -> dict[str, Any]:
        """FuzzyPD's (sigma, nu, radius, dead_zone) of the robust modification: none for a fixed controller."""
        return robust_parameters([], n_joints, f"controllers[{self.name}].robust")


class FixedFuzzyController(FuzzyController):
    """PD + T1/IT2 TSK with fixed consequents (Sec. 4.2); with T1 sets the output is scaled by k = m + n."""

    type: Literal["fuzzy_fixed"]

    example: ClassVar[dict[str, Any]] = {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"}


class VaryingFuzzyController(FuzzyController):
    """PD + T1/IT2 TSK whose consequents Θ adapt online (Sec. 4.3, (4.50))."""

    type: Literal["fuzzy_varying"]

    example: ClassVar[dict[str, Any]] = {"name": "IT2 varying", "type": "fuzzy_varying", "sets": "it2", "lambda": 1.0}
    lambda_: PerJoint = Field(alias="lambda", description="Λ of r = ė_n + Λe_n (diagonal)")
    law: Literal["gradient", "algebraic"] = Field("gradient", description="reading of (4.50)")
    shared_theta: bool = Field(False, description="one Θ for all joints, as (4.25) prints it")
    robust: RobustConfig | list[RobustConfig] = Field(
        default_factory=NoRobustness,
        description="robust modification of the gradient law (mrrsim.control.robust), or a list of them: none, "
        "sigma, e_modification, projection, dead_zone",
    )

    @model_validator(mode="after")
    def _robust_gradient(self) -> VaryingFuzzyController:
        found = kinds(self.robust)
        if found and self.law != "gradient":
            raise ValueError(f"robust: {found[0]} modifies the gradient law, and law is {self.law!r}")
        return self

    @property
    def modifications(self) -> list:
        """The robust modifications, as a list."""
        return as_list(self.robust)

    @field_validator("engine")
    @classmethod
    def _linear_engine(cls, engine: str) -> str:
        if engine in ENGINES and not ENGINES[engine].linear:
            raise ValueError(
                f"{engine!r} is not linear in the consequents, so they cannot adapt; use one of {[n for n, e in ENGINES.items() if e.linear]}"
            )
        return engine

    @property
    def adapts(self) -> bool:
        return True

    @property
    def theta0(self) -> np.ndarray:
        """[a¹₁ … a⁹₁, a¹₂ … a⁹₂], the layout of FuzzyPD's Θ (4.27)."""
        return np.concatenate([self.consequents.a1, self.consequents.a2])

    def adaptation(self, n_joints: int) -> tuple[str, np.ndarray, bool]:
        return self.law, per_joint(self.lambda_, n_joints, f"controllers[{self.name}].lambda"), self.shared_theta

    def robustness(self, n_joints: int) -> dict[str, Any]:
        return robust_parameters(self.modifications, n_joints, f"controllers[{self.name}].robust")

    def sensed(self, sensing: Sensing, tuning: TuningConfig, n_joints: int) -> VaryingFuzzyController:
        """A dead zone without a width gets ``sigmas`` standard deviations of r's sensor noise,
        per joint (:func:`~mrrsim.control.robust.noise_band`); the compensator's likewise."""
        out = super().sensed(sensing, tuning, n_joints)
        if not unsized(self.robust):
            return out
        lam = self.adaptation(n_joints)[1]
        e, e_dot = (
            np.radians(per_joint(getattr(tuning, k), n_joints, self.tuning_key(k)))
            for k in ("e_range_deg", "e_dot_range_deg_s")
        )
        band = [noise_band(*sensing, e[j], e_dot[j], lam[j]) for j in range(n_joints)]
        return out.model_copy(update={"robust": sized(self.robust, band)})


def build_fuzzy_pd(rows: Sequence[ControllerRow], n_joints: int) -> FuzzyPD:
    """One :class:`FuzzyPD` law whose row b is the fixed or varying controller rows[b]."""

    def stacked(key: str) -> np.ndarray:
        return np.stack([per_joint(getattr(t, key), n_joints, cfg.tuning_key(key)) for cfg, t in rows])

    engine = ENGINES[rows[0].config.engine]
    params = {
        p: [t.m if p == "m" else t.n if p == "n" else cfg.engine_params[p] for cfg, t in rows] for p in engine.params
    }
    laws, lams, shared = zip(*(cfg.adaptation(n_joints) for cfg, _ in rows))
    robust = [cfg.robustness(n_joints) for cfg, _ in rows]
    return FuzzyPD(
        [cfg.rule_base(t) for cfg, t in rows],
        engine.name,
        kp=stacked("kp"),
        kd=stacked("kd"),
        gain=stacked("fuzzy_gain"),
        e_scale=np.radians(stacked("e_range_deg")),
        e_dot_scale=np.radians(stacked("e_dot_range_deg_s")),
        params=params,
        lam=np.array(lams),
        adaptation=list(laws),
        shared=list(shared),
        f=[np.asarray(t.adaptation_gain, dtype=float) for _, t in rows],
        **{k: [r[k] for r in robust] for k in ("sigma", "nu", "radius")},
        dead_zone=np.array([r["dead_zone"] for r in robust]),
        compensator=None
        if rows[0].config.compensator is None
        else build_compensator(
            [(cfg.compensator, t, f"controllers[{cfg.name}].compensator") for cfg, t in rows], n_joints
        ),
    )


def _structure(row: ControllerRow) -> tuple[str, int | None]:
    """What rows of one law share: the engine, and the compensator's centres (None: no compensator)."""
    compensator = row.config.compensator
    return row.config.engine, None if compensator is None else compensator.centres


register_controller("fuzzy_fixed", FixedFuzzyController, build_fuzzy_pd, stack_key=_structure)
register_controller("fuzzy_varying", VaryingFuzzyController, build_fuzzy_pd, stack_key=_structure)

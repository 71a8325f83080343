"""The fuzzy-PD controllers of Sec. 4.2–4.4 as config entries: ``fuzzy_fixed`` and ``fuzzy_varying``.

Both build rows of one :class:`~mrrsim.control.fuzzy_pd.FuzzyPD` law, so that fixed and
varying controllers of any sets, tuning, consequents and membership functions stack, as long as
they use one inference engine and compensators of one size (or none).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re
from pathlib import Path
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
from mrrsim.fuzzy import (
    ENGINES,
    IntervalSet,
    LinearConsequents,
    RuleBase,
    Trapezoidal,
    macvicar_whelan_rule_base,
    resolve_engine,
)
from mrrsim.fuzzy.coverage import first_uncovered
from mrrsim.fuzzy.io import FuzzyFileError, SugenoSystem, parse_system
from mrrsim.fuzzy.io.sugeno import REDUCTION_OF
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

    sets: Literal["it2", "t1"] = Field(description="IT2 or T1 sets (Fig. 4.1); with a rules_file, the file's type by default")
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
    rules_file: str | None = Field(
        None,
        description="a MATLAB .fis or IEEE 1855 FML (.xml, .fml) file whose rule base this controller runs instead of "
        "Tables 4.1-4.2 (relative to the config; read into rules_text at load): two inputs on Range [-1 1], e_n and "
        "ė_n, any sets and number of rules, outputs linear in them without a constant (4.1); sets and engine default to the file's own (t1 for a "
        "type-1 file; it2 and its type reduction for an interval type-2 one)",
    )
    rules_inputs: tuple[str, str] | None = Field(
        None, description="the rules_file inputs that are e_n and ė_n, by name (default: its first and second)"
    )
    rules_text: str | None = Field(None, description="rules_file's text, read in when the config is loaded")

    @model_validator(mode="before")
    @classmethod
    def _file_engine(cls, data: Any) -> Any:
        """With a rules_file, what the file says and the entry does not: its engine, and its sets
        (t1 for a type-1 file, it2 for an interval type-2 one)."""
        if not isinstance(data, dict) or data.get("rules_file") is None or {"engine", "sets"} <= data.keys():
            return data
        system = _rules_system(data.get("rules_file"), data.get("rules_text"), None)
        own = {"engine": system.engine, "sets": "t1" if system.type_reduction is None else "it2"}
        return {**own, **data}

    @field_validator("engine")
    @classmethod
    def _known_engine(cls, engine: str) -> str:
        resolve_engine(engine)
        return engine

    @model_validator(mode="after")
    def _consistent(self) -> FuzzyController:
        if self.rules_file is not None:
            self._check_rules_file()
        elif self.rules_inputs is not None or self.rules_text is not None:
            raise ValueError("rules_inputs and rules_text go with a rules_file")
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

    def rules_system(self) -> SugenoSystem | None:
        """The rules_file's system with its inputs in the order (e_n, ė_n); None without a file."""
        return None if self.rules_file is None else _rules_system(self.rules_file, self.rules_text, self.rules_inputs)

    def _check_rules_file(self) -> None:
        """What the fuzzy-PD law needs of a file's system: e_n and ė_n on [-1, 1], outputs aⁱ₁e_n + aⁱ₂ė_n."""
        # what the user wrote: a field set to other than its default (a dump of the entry, as tuning
        # and best.yaml write it, sets every field, at its default)
        given = {
            name
            for name in ("membership", "consequents")
            if name in self.model_fields_set
            and getattr(self, name) != type(self).model_fields[name].get_default(call_default_factory=True)
        }
        if given:
            raise ValueError(f"rules_file gives the sets and consequents; drop {sorted(given)}")
        system = self.rules_system()
        where = f"rules_file {self.rules_file}"
        if len(system.inputs) != 2:
            raise ValueError(f"{where}: the law's rule base has two inputs (e_n, ė_n), the file {len(system.inputs)}")
        for variable, role in zip(system.inputs, ("e_n", "ė_n")):
            if variable.range != (-1.0, 1.0):
                raise ValueError(
                    f"{where}: input {variable.name!r} ({role}) has Range {list(variable.range)}; the law feeds it on "
                    "[-1, 1], normalised by tuning.e_range_deg and e_dot_range_deg_s, so its Range must be [-1 1]"
                )
        offsets = [mf.name for mf in system.output.mfs if mf.params[-1] != 0.0]
        if offsets:
            raise ValueError(
                f"{where}: output MFs {offsets} have a constant term; the law's consequents are aⁱ₁e_n + aⁱ₂ė_n (4.1)"
            )
        if (system.type_reduction is None) != (self.sets == "t1"):
            kind = "T1" if system.type_reduction is None else "IT2"
            raise ValueError(f"{where}: the file's sets are {kind}; set sets: {kind.lower()}")

    def consequent_columns(self) -> tuple[list[float], list[float]]:
        """(aⁱ₁, aⁱ₂) of every rule: the file's, or the configured ones (Table 4.2 by default)."""
        system = self.rules_system()
        if system is None:
            return list(self.consequents.a1), list(self.consequents.a2)
        a = system.consequents()  # [a₀, a₁, a₂] per rule: two inputs, a₀ = 0 (checked at load)
        return list(a[:, 1]), list(a[:, 2])

    def rule_base(self, tuning: TuningConfig) -> RuleBase:
        """The 9-rule base of Tables 4.1–4.2 with this controller's sets and consequents, or the
        rules_file's base (its own sets, rules and consequents; tuning.fou_half_width does not apply)."""
        system = self.rules_system()
        if system is not None:
            base = system.fuzzy_system().rule_base
            a1, a2 = self.consequent_columns()
            consequents = LinearConsequents(np.column_stack([np.zeros(len(a1)), a1, a2]))
            return RuleBase(base.terms, base.antecedents, consequents, base.tnorm, base.term_names)
        terms = None if self.membership is None else self.membership.terms()
        c = self.consequents
        return macvicar_whelan_rule_base(self.sets, fou=tuning.fou_half_width, a1=c.a1, a2=c.a2, terms=terms)

    def sugeno_system(self, tuning: TuningConfig) -> tuple[SugenoSystem, str]:
        """This controller's fuzzy system y(e_n, ė_n) as a .fis/FML system, and a note on what it is
        (the normalisation and K_u that the law puts around it; for a varying controller, that the
        consequents are Θ₀, the configured ones before any adaptation). An engine MATLAB's format
        cannot express (the m/n and q engines, Nie-Tan, Wu-Mendel) is refused, naming it."""
        system, base = self.rules_system(), self.rule_base(tuning)
        if system is not None and (system.engine == self.engine or (system.type_reduction and self.engine in REDUCTION_OF)):
            # the file as read (its names, ranges, MFs and methods: no tuning key enters a file's base),
            # with the controller's type reduction where it chose another
            out = system if system.engine == self.engine else dataclasses.replace(system, type_reduction=REDUCTION_OF[self.engine])
        else:
            names = [v.name for v in system.inputs] if system is not None else ["e_n", "e_dot_n"]
            a = base.consequents.coefficients
            reach = float(np.max(np.abs(a[:, 1]) + np.abs(a[:, 2])))  # |y| ≤ max(|a1| + |a2|) on [-1, 1]²
            try:
                inputs = [(n, (-1.0, 1.0)) for n in names]
                name = re.sub(r"\W+", "_", self.name).strip("_") or "controller"  # a MATLAB name: no spaces
                out = SugenoSystem.from_rule_base(base, self.engine, name, inputs, ("u", (-reach, reach)))
            except FuzzyFileError as err:
                raise ValueError(f"controllers[{self.name}]: {err}") from None
        note = (
            f"mrrsim controller {self.name!r} ({self.type}, {self.sets.upper()} sets, engine {self.engine}): "
            f"y(e_n, de_n), e_n = e/e_range clipped to [-1, 1] (e_range_deg = {tuning.e_range_deg}), "
            f"de_n = de/e_dot_range likewise (e_dot_range_deg_s = {tuning.e_dot_range_deg_s}); "
            f"the law applies tau = Kp e + Kd de + K_u y with K_u = {tuning.fuzzy_gain} N m."
        )
        if self.adapts:
            note += " The consequents are Theta_0, the configured ones before adaptation, not a run's final Theta."
        return out, note

    def adaptation(self, n_joints: int) -> tuple[str, np.ndarray, bool]:
        """(law, Λ, shared Θ) of the adaptation: none for a fixed controller."""
        return "none", np.zeros(n_joints), False

    def robustness(self, n_joints: int) -> dict[str, Any]:
        """FuzzyPD's (sigma, nu, radius, dead_zone) of the robust modification: none for a fixed controller."""
        return robust_parameters([], n_joints, f"controllers[{self.name}].robust")


class FixedFuzzyController(FuzzyController):
    """PD + T1/IT2 TSK with fixed consequents (Sec. 4.2); with T1 sets the output is scaled by k = m + n."""

    type: Literal["fuzzy_fixed"] = Field(description="the registered controller type")

    example: ClassVar[dict[str, Any]] = {"name": "IT2 fixed", "type": "fuzzy_fixed", "sets": "it2"}


class VaryingFuzzyController(FuzzyController):
    """PD + T1/IT2 TSK whose consequents Θ adapt online (Sec. 4.3, (4.50))."""

    type: Literal["fuzzy_varying"] = Field(description="the registered controller type")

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
        """[a¹₁ … aᴹ₁, a¹₂ … aᴹ₂], the layout of FuzzyPD's Θ (4.27): 2M entries per joint (M = 9 for
        Tables 4.1–4.2, the file's number of rules for a rules_file)."""
        return np.concatenate(self.consequent_columns())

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


@functools.lru_cache(maxsize=32)
def _rules_system(path: str | None, text: str | None, inputs: tuple[str, ...] | None) -> SugenoSystem:
    """The system in a rules_file (its text as read at load, else the file), inputs in ``inputs``'
    order; parsed once per text (a SugenoSystem is immutable), however often a config asks."""
    try:
        system = parse_system(Path(path).read_text() if text is None else text, path)
        return system if inputs is None else system.with_inputs(inputs)
    except (FuzzyFileError, OSError) as err:
        raise ValueError(f"rules_file: {err}") from None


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


def _structure(row: ControllerRow) -> tuple:
    """What rows of one law share: the engine, the compensator's centres (None: no compensator), and
    the rule base's shape: None for Tables 4.1–4.2, else the rules_file's rules, MF types and AND."""
    compensator, system = row.config.compensator, row.config.rules_system()
    shape = None
    if system is not None:
        kinds = tuple(tuple(mf.kind for mf in v.mfs) for v in system.inputs)
        shape = (tuple(r.antecedent for r in system.rules), kinds, system.and_method)
    return row.config.engine, None if compensator is None else compensator.centres, shape


register_controller("fuzzy_fixed", FixedFuzzyController, build_fuzzy_pd, stack_key=_structure)
register_controller("fuzzy_varying", VaryingFuzzyController, build_fuzzy_pd, stack_key=_structure)

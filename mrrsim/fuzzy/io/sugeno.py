"""A Sugeno fuzzy system as plain data: what a MATLAB ``.fis`` file and an IEEE 1855 FML file
describe, in MATLAB's vocabulary (MF types ``trimf``, ``trapmf``, ``gaussmf``, ``gbellmf``,
``gauss2mf``; outputs ``constant`` and ``linear`` [a₁ … aₙ c]; ``prod``/``min`` AND methods; the
type reductions ``karnikmendel``, ``ekm``, ``iasc``, ``eiasc``). :class:`SugenoSystem` builds
mrrsim's :class:`~mrrsim.fuzzy.system.FuzzySystem` of it, and is built from an mrrsim rule base.

What it can hold is what mrrsim's core can evaluate exactly (see :mod:`mrrsim.fuzzy.io.fis` for
what each format refuses):

- input sets: trimf [a b c] (a < b < c), trapmf [a b c d] (±inf feet make shoulders), gaussmf
  [σ c], gbellmf [a b c], and gauss2mf [σ₁ c₁ σ₂ c₂] with σ₁ = σ₂ and c₁ ≤ c₂ (mrrsim's
  :class:`GaussianPlateau`; a gauss2mf of two widths is refused);
- an interval type-2 input set as its upper MF with the lower MF's (scale, lag) or (scale,
  lag_left, lag_right), MATLAB's ``LowerScale`` and ``LowerLag`` (fismftype2): the lower MF is
  the upper MF's type, of height scale, starting to rise where the upper MF reaches the lag. For
  trimf and trapmf that is the same shape with its feet moved in, a′ = a + lag_left·(b − a),
  d′ = d − lag_right·(d − c); for the smooth MFs only lag 0 (the upper MF scaled) is one of
  mrrsim's shapes, and a lag > 0 is refused;
- complete AND rules of weight 1 over every input (:class:`RuleBase` is that, and the compiled
  controller tick evaluates it), each naming one output MF;
- a type-2 system's output is the mean of the type-reduced end points, as MathWorks defines a
  sugfistype2 output; ``iasc`` runs mrrsim's ``km`` (IASC searches for the same exact end points).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.interval_sets import IntervalSet
from mrrsim.fuzzy.membership import (
    FloatArray,
    Gaussian,
    GaussianPlateau,
    GeneralizedBell,
    MembershipFunction,
    Trapezoidal,
)
from mrrsim.fuzzy.rules import LinearConsequents, RuleBase
from mrrsim.fuzzy.system import FuzzySystem


class FuzzyFileError(ValueError):
    """A fuzzy-system file mrrsim cannot read or write: the message names the file, the line (or
    element) and the feature."""


#: MATLAB's type-reduction names → mrrsim's engine; iasc computes KM's exact end points.
TYPE_REDUCTION = {"karnikmendel": "km", "ekm": "ekm", "iasc": "km", "eiasc": "eiasc"}
#: mrrsim's IT2 engines → the type reduction a file writes for each.
REDUCTION_OF = {"km": "karnikmendel", "ekm": "ekm", "eiasc": "eiasc"}
#: MATLAB's AND methods → mrrsim's t-norms.
AND_METHODS = {"prod": "product", "min": "minimum"}
#: Parameters per input MF type.
INPUT_MFS = {"trimf": 3, "trapmf": 4, "gaussmf": 2, "gbellmf": 3, "gauss2mf": 4}


@dataclasses.dataclass(frozen=True)
class Membership:
    """One ``MF<k>=`` line: its name, MATLAB type, parameters, and for an IT2 input set the lower
    MF as (scale, lag) or (scale, lag_left, lag_right).

    Parameters
    ----------
    name
        The MF's name.
    kind
        MATLAB's type (``trimf``, ``gaussmf``, ``linear``, …).
    params
        Its parameters as the file writes them.
    lower
        For an IT2 input set, the lower MF as (scale, lag) or (scale, lag_left, lag_right); None: type 1.
    """

    name: str
    kind: str
    params: tuple[float, ...]
    lower: tuple[float, ...] | None = None


@dataclasses.dataclass(frozen=True)
class Variable:
    """An ``[Input<k>]`` or ``[Output1]`` section.

    Parameters
    ----------
    name
        The variable's name.
    range
        Its range (low, high).
    mfs
        Its membership functions.
    """

    name: str
    range: tuple[float, float]
    mfs: tuple[Membership, ...]


@dataclasses.dataclass(frozen=True)
class Rule:
    """One rule: the (1-based) MF of each input, and of the output.

    Parameters
    ----------
    antecedent
        The 1-based MF of each input (0: the input is not used).
    consequent
        The 1-based output MF.
    """

    antecedent: tuple[int, ...]
    consequent: int


@dataclasses.dataclass(frozen=True)
class SugenoSystem:
    """A Sugeno system as plain data (equal when every field is): :meth:`fuzzy_system`
    builds mrrsim's :class:`FuzzySystem` of it. ``type_reduction`` is MATLAB's name, or None for a
    type-1 system.

    Parameters
    ----------
    name
        The system's name.
    inputs
        Its input variables, in order.
    output
        Its output variable (constant or linear MFs).
    rules
        Its rules.
    and_method, or_method, imp_method, agg_method, defuzz_method
        MATLAB's methods, as the file names them.
    type_reduction
        MATLAB's type reduction (``karnikmendel``, ``ekm``, ``iasc``, ``eiasc``); None: a type-1 system.
    """

    name: str
    inputs: tuple[Variable, ...]
    output: Variable
    rules: tuple[Rule, ...]
    and_method: str = "prod"
    or_method: str = "probor"
    imp_method: str = "prod"
    agg_method: str = "sum"
    defuzz_method: str = "wtaver"
    type_reduction: str | None = None

    @property
    def engine(self) -> str:
        """mrrsim's inference engine: the T1 weighted average, or the type reduction's."""
        return "t1" if self.type_reduction is None else TYPE_REDUCTION[self.type_reduction]

    def consequents(self) -> np.ndarray:
        """Each rule's consequent row [a₀, a₁ … aₙ] (M, n + 1), of its output MF."""
        return np.array([_consequent(self.output.mfs[r.consequent - 1], len(self.inputs)) for r in self.rules])

    def rule_base(self) -> RuleBase:
        """The rule base: each input's sets, the antecedents, and each rule's output MF as its consequents."""
        terms = [[input_set(mf) for mf in variable.mfs] for variable in self.inputs]
        rows = self.consequents()
        if all(mf.kind == "constant" for mf in self.output.mfs):
            rows = rows[:, :1]
        return RuleBase(
            terms,
            np.array([r.antecedent for r in self.rules]) - 1,
            LinearConsequents(rows),
            AND_METHODS[self.and_method],
            [[mf.name for mf in variable.mfs] for variable in self.inputs],
        )

    def with_inputs(self, names: Sequence[str]) -> SugenoSystem:
        """The same system with its inputs in the order ``names`` gives (every input's name once):
        the antecedents and the linear outputs' coefficients follow.

        Parameters
        ----------
        names
            Every input's name, once, in the new order.
        """
        have = [v.name for v in self.inputs]
        if sorted(names) != sorted(have) or len(set(names)) != len(names):
            raise FuzzyFileError(f"{self.name}: the inputs are {have}, not {list(names)}")
        order = [have.index(n) for n in names]
        outputs = tuple(
            mf
            if mf.kind == "constant"
            else dataclasses.replace(mf, params=(*(mf.params[k] for k in order), mf.params[-1]))
            for mf in self.output.mfs
        )
        rules = tuple(Rule(tuple(r.antecedent[k] for k in order), r.consequent) for r in self.rules)
        inputs = tuple(self.inputs[k] for k in order)
        return dataclasses.replace(
            self, inputs=inputs, output=dataclasses.replace(self.output, mfs=outputs), rules=rules
        )

    def fuzzy_system(self) -> FuzzySystem:
        """mrrsim's system of this one, built once (the sets' FOU checks are the cost) and kept."""
        return self._system

    @functools.cached_property
    def _system(self) -> FuzzySystem:
        return FuzzySystem(self.rule_base(), self.engine)

    def summary(self) -> str:
        """The system in a few lines: its kind, each variable's range and MFs, the rules."""
        kind = "type-1 Sugeno" if self.type_reduction is None else f"interval type-2 Sugeno ({self.type_reduction})"
        lines = [f"{self.name}: {kind}, AND {self.and_method}, {len(self.rules)} rules, mrrsim engine {self.engine}"]
        for role, variable in [("input", v) for v in self.inputs] + [("output", self.output)]:
            mfs = ", ".join(
                f"{mf.name} {mf.kind} {list(mf.params)}" + ("" if mf.lower is None else f" lower {list(mf.lower)}")
                for mf in variable.mfs
            )
            lines.append(f"  {role} {variable.name} on {list(variable.range)}: {mfs}")
        for rule in self.rules:
            terms = " and ".join(f"{v.name} is {v.mfs[i - 1].name}" for v, i in zip(self.inputs, rule.antecedent))
            lines.append(f"  if {terms} then {self.output.name} is {self.output.mfs[rule.consequent - 1].name}")
        return "\n".join(lines)

    def evaluate(self, x: ArrayLike) -> FloatArray:
        """The crisp output at inputs x of shape (..., n_inputs).

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        return self.fuzzy_system().evaluate(x)

    @classmethod
    def from_rule_base(
        cls,
        rule_base: RuleBase,
        engine: str,
        name: str,
        inputs: Sequence[tuple[str, tuple[float, float]]],
        output: tuple[str, tuple[float, float]],
    ) -> SugenoSystem:
        """The ``.fis`` system of an mrrsim rule base evaluated with ``engine`` (``t1``, or ``km``,
        ``ekm``, ``eiasc`` for an IT2 base): each rule gets its own output MF. ``inputs`` and
        ``output`` are (name, range) pairs. An engine or set that MATLAB's format cannot express is
        refused with a :class:`FuzzyFileError` naming it.

        Parameters
        ----------
        rule_base
            The rule base.
        engine
            ``t1``, or ``km``, ``ekm``, ``eiasc`` for an IT2 base.
        name
            The system's name.
        inputs
            Each input's (name, range).
        output
            The output's (name, range).
        """
        if rule_base.rows is not None or rule_base.consequents.is_interval:
            raise FuzzyFileError(f"{name}: a row-stacked base or interval consequents have no .fis form")
        if engine != "t1" and engine not in REDUCTION_OF:
            raise FuzzyFileError(
                f"{name}: engine {engine!r} has no .fis form: MATLAB's Sugeno systems are the T1 weighted average "
                "(wtaver) and, for interval type 2, the type reductions karnikmendel, ekm, iasc and eiasc"
            )
        if (engine == "t1") != rule_base.is_type1:
            raise FuzzyFileError(f"{name}: engine {engine!r} with {'T1' if rule_base.is_type1 else 'IT2'} sets")
        tnorms = {v: k for k, v in AND_METHODS.items()}
        if rule_base.tnorm not in tnorms:
            raise FuzzyFileError(f"{name}: t-norm {rule_base.tnorm!r} has no .fis AndMethod")
        names = rule_base.term_names or [[f"mf{k + 1}" for k in range(len(t))] for t in rule_base.terms]
        variables = tuple(
            Variable(label, tuple(map(float, span)), tuple(_membership(n, t, name) for n, t in zip(term_names, terms)))
            for (label, span), term_names, terms in zip(inputs, names, rule_base.terms)
        )
        a = rule_base.consequents.coefficients
        linear = a.shape[1] > 1
        outputs = tuple(
            Membership(f"r{i + 1}", "linear", tuple(map(float, [*row[1:], row[0]])))
            if linear
            else Membership(f"r{i + 1}", "constant", (float(row[0]),))
            for i, row in enumerate(a)
        )
        rules = tuple(Rule(tuple(int(k) + 1 for k in row), i + 1) for i, row in enumerate(rule_base.antecedents))
        return cls(
            name,
            variables,
            Variable(output[0], tuple(map(float, output[1])), outputs),
            rules,
            and_method=tnorms[rule_base.tnorm],
            type_reduction=None if engine == "t1" else REDUCTION_OF[engine],
        )


def _consequent(mf: Membership, n_inputs: int) -> list[float]:
    """A rule's consequent row [a₀, a₁ … aₙ] of its output MF."""
    if mf.kind == "constant":
        return [mf.params[0]] + [0.0] * n_inputs
    return [mf.params[-1], *mf.params[:-1]]


def _type1(mf: Membership, height: float = 1.0) -> MembershipFunction:
    p = mf.params
    if mf.kind == "trimf":
        return Trapezoidal(p[0], p[1], p[1], p[2], height)
    if mf.kind == "trapmf":
        return Trapezoidal(*p, height)
    if mf.kind == "gaussmf":
        return Gaussian(p[1], p[0], height)
    if mf.kind == "gbellmf":
        return GeneralizedBell(*p, height)
    if p[0] != p[2] or p[1] > p[3]:
        raise ValueError(
            "gauss2mf with two widths, or c1 > c2, is not representable: mrrsim's Gaussian plateau has one σ "
            f"and c1 <= c2 (got {list(p)})"
        )
    return GaussianPlateau(p[1], p[3], p[0], height)


def input_set(mf: Membership) -> MembershipFunction | IntervalSet:
    """mrrsim's set of an input MF line: T1, or IT2 from the upper MF with its lower scale and lag."""
    upper = _type1(mf)
    if mf.lower is None:
        return upper
    scale, lags = mf.lower[0], (mf.lower[1:] * 2)[:2]
    if not 0 < scale <= 1 or not all(0 <= lag < 1 for lag in lags):
        raise ValueError(f"the lower MF needs 0 < scale <= 1 and 0 <= lag < 1, got {list(mf.lower)}")
    if mf.kind in ("trimf", "trapmf"):
        a, b, c, d = upper.a.item(), upper.b.item(), upper.c.item(), upper.d.item()
        feet = (a if math.isinf(a) else a + lags[0] * (b - a), d if math.isinf(d) else d - lags[1] * (d - c))
        return IntervalSet(Trapezoidal(feet[0], b, c, feet[1], scale), upper)
    if any(lags):
        raise ValueError(
            f"a lower {mf.kind} with lag > 0 is not representable (mrrsim's {type(upper).__name__} is one "
            "shape; only lag 0, the upper MF scaled, is)"
        )
    return IntervalSet(_type1(mf, scale), upper)


def _membership(name: str, term: MembershipFunction | IntervalSet, system: str) -> Membership:
    """The MF line of an mrrsim set, or a FuzzyFileError saying why it has none."""
    if isinstance(term, IntervalSet):
        upper = _membership(name, term.upper, system)
        lower = _membership(name, _unit(term.lower), system)
        scale = _scalar(term.lower.height)
        if upper.kind != lower.kind or not isinstance(term.lower, Trapezoidal) and upper.params != lower.params:
            raise FuzzyFileError(
                f"{system}: term {name!r}: its lower MF is not its upper MF scaled (MATLAB's scale and lag)"
            )
        if upper.kind in ("trimf", "trapmf"):
            up, low = term.upper, term.lower
            a, b, c, d = (_scalar(getattr(up, k)) for k in "abcd")
            if (_scalar(low.b), _scalar(low.c)) != (b, c):
                raise FuzzyFileError(
                    f"{system}: term {name!r}: its lower trapezoid's shoulders differ from the upper's, and MATLAB's "
                    "lower MF (scale and lag) keeps the upper MF's shoulders, so the set has no .fis form"
                )
            left = 0.0 if math.isinf(a) else (_scalar(low.a) - a) / (b - a)
            right = 0.0 if math.isinf(d) else (d - _scalar(low.d)) / (d - c)
            lower_params = (scale, left) if left == right else (scale, left, right)
        else:
            lower_params = (scale, 0.0)
        return dataclasses.replace(upper, lower=lower_params)
    if not np.all(term.height == 1.0):
        raise FuzzyFileError(f"{system}: term {name!r}: a T1 set of height {term.height} has no .fis form")
    if isinstance(term, Trapezoidal):
        a, b, c, d = (_scalar(getattr(term, k)) for k in "abcd")
        return (
            Membership(name, "trimf", (a, b, d))
            if b == c and math.isfinite(b)
            else Membership(name, "trapmf", (a, b, c, d))
        )
    if isinstance(term, Gaussian):
        return Membership(name, "gaussmf", (_scalar(term.sigma), _scalar(term.mean)))
    if isinstance(term, GeneralizedBell):
        return Membership(name, "gbellmf", (_scalar(term.a), _scalar(term.b), _scalar(term.c)))
    if isinstance(term, GaussianPlateau):
        s = _scalar(term.sigma)
        return Membership(name, "gauss2mf", (s, _scalar(term.left_mean), s, _scalar(term.right_mean)))
    raise FuzzyFileError(f"{system}: term {name!r}: MATLAB's .fis has no {type(term).__name__}")


def _scalar(value: ArrayLike) -> float:
    return float(np.asarray(value).item())


def _unit(mf: MembershipFunction) -> MembershipFunction:
    """``mf`` at height 1."""
    return type(mf)(**{**{f: getattr(mf, f) for f in mf._fields}, "height": 1.0})

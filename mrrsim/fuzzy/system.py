"""A fuzzy system: a rule base evaluated through one inference engine."""

from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from mrrsim.fuzzy.coverage import CoverageError
from mrrsim.fuzzy.engines import resolve_engine
from mrrsim.fuzzy.membership import FloatArray
from mrrsim.fuzzy.rules import RuleBase

Uncovered = Literal["raise", "upper"]


class Inference(NamedTuple):
    """A system's output with the firing interval that produced it (for recording)."""

    y: FloatArray
    f_lower: FloatArray
    f_upper: FloatArray


class FuzzySystem:
    """A rule base evaluated with an inference engine.

    Parameters
    ----------
    rule_base
        The rules, their membership functions and consequents.
    engine
        A name from :data:`~mrrsim.fuzzy.engines.ENGINES`.
    uncovered
        What happens where every lower firing strength is zero: ``"raise"`` (default) raises
        :class:`~mrrsim.fuzzy.coverage.CoverageError`, naming the input; with ``"upper"`` the upper
        firing strengths stand in for the lower ones there, so the system acts as the T1 system of
        its upper MFs at those inputs (inputs that no upper MF covers still raise).
    **params
        The engine's design parameters: ``m`` and ``n`` for ``"tsk4"``/``"tsk5"``, ``q`` for
        ``"tsk2"``/``"tsk3"``.
    """

    def __init__(
        self, rule_base: RuleBase, engine: str = "tsk5", *, uncovered: Uncovered = "raise", **params: ArrayLike
    ):
        spec = resolve_engine(engine)
        if set(params) != set(spec.params):
            raise ValueError(f"engine {engine!r} takes parameters {list(spec.params)}, got {sorted(params)}")
        if rule_base.consequents.is_interval and not spec.interval_consequents:
            raise ValueError(f"engine {engine!r} needs crisp consequents; use km, ekm, eiasc or wu_mendel")
        if spec.type1_only and not rule_base.is_type1:
            raise ValueError(f"engine {engine!r} is the T1 weighted average and needs a rule base of T1 sets")
        if uncovered not in ("raise", "upper"):
            raise ValueError(f"uncovered must be 'raise' or 'upper', got {uncovered!r}")
        self.rule_base = rule_base
        self.engine = spec
        self.params = dict(params)
        self.uncovered = uncovered

    def evaluate(self, x: ArrayLike) -> FloatArray:
        """Crisp output of shape (...) for inputs x of shape (..., n_inputs).

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        return self._infer(x)[0]

    def infer(self, x: ArrayLike) -> Inference:
        """The output and the firing interval (f̲, f̄) of shape (..., M) behind it.

        Parameters
        ----------
        x
            Inputs of shape (..., n_inputs).
        """
        return Inference(*self._infer(x))

    def _infer(self, x: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        x = np.asarray(x, dtype=float)
        n = self.rule_base.n_inputs
        if x.shape[-1:] != (n,):
            raise ValueError(f"inputs must have shape (..., {n}), got {x.shape}")
        f_lower, f_upper = self.rule_base.firing_interval(x)
        if self.uncovered == "upper":
            f_lower = np.where(f_lower.sum(axis=-1, keepdims=True) > 0, f_lower, f_upper)
        y_left, y_right = self.rule_base.rule_outputs(x)
        try:
            return self.engine.output(f_lower, f_upper, y_left, y_right, **self.params), f_lower, f_upper
        except CoverageError as err:
            raise _explain(err, x) from None

    __call__ = evaluate


def _explain(err: CoverageError, x: FloatArray) -> CoverageError:
    """The engine's error restated with the offending input values."""
    index = err.indices[0]
    point = x[index]
    more = f" (and {len(err.indices) - 1} more)" if len(err.indices) > 1 else ""
    if not np.all(np.isfinite(point)):
        reason = "it is not finite"
    else:
        reason = f"every {err.bound} firing strength is zero there: it lies outside the coverage of the {err.bound} MFs"
    return CoverageError(f"input x = {point.tolist()} at batch index {index}{more}: {reason}", err.indices, err.bound)

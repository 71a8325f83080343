"""The registry of inference engines a :class:`~mrrsim.fuzzy.system.FuzzySystem` can use.

Each entry adapts one engine to the common call ``output(f_lower, f_upper, y_left, y_right,
**params) -> y`` and says which parameters it takes and whether it accepts interval
consequents. An engine that is linear in crisp rule outputs (y = Σφⁱyⁱ) also gives
``weights(f, **params) -> φ`` from the stacked firing strengths f (..., 2, M) of
:meth:`~mrrsim.fuzzy.rules.RuleBase.firing`: the regressor that adaptive controllers need.
Parameters broadcast against the firing strengths' leading axes, so an engine evaluates rows
of a row-stacked rule base with a parameter per row in one call. ``kernel`` names the compiled
kernel a controller tick runs (:mod:`mrrsim.fuzzy.kernels`): its code and how the engine's
parameters become the kernels' two (p, p′). A new engine is one function in its own module plus
one line here (and a branch of the kernels); the contract tests run over every entry.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Mapping

import numpy as np

from mrrsim.fuzzy import closed_form, type_reduction, wu_mendel
from mrrsim.fuzzy.membership import FloatArray
from mrrsim.registry import Registry

ENGINE_CODES = {name: code for code, name in enumerate(("T1", "TSK1", "TSK4", "TSK5", "KM", "EKM", "EIASC", "WU_MENDEL"))}
"""The compiled kernels' engine codes by name (:mod:`mrrsim.fuzzy.kernels`; the C export's
``ENGINE_<name>``), declared once."""
T1, TSK1, TSK4, TSK5, KM, EKM, EIASC, WU_MENDEL = ENGINE_CODES.values()


def _mn(params: Mapping[str, FloatArray]) -> tuple[FloatArray, FloatArray]:
    return params["m"], params["n"]


def _q(params: Mapping[str, FloatArray]) -> tuple[FloatArray, FloatArray]:
    """tsk2 is tsk5 and tsk3 is tsk4 with m = q, n = 1 − q, as closed_form computes them."""
    return params["q"], 1.0 - np.asarray(params["q"], dtype=float)


def _none(params: Mapping[str, FloatArray]) -> tuple[float, float]:
    return 0.0, 0.0


@dataclasses.dataclass(frozen=True)
class Engine:
    """An inference engine: its output function, its parameters, what consequents it takes, and the compiled
    kernel that runs it in a controller's tick."""

    name: str
    """The engine's registered name."""
    output: Callable[..., FloatArray]
    """``output(f_lower, f_upper, y_left, y_right, **params) -> y``, the crisp output (...)."""
    params: tuple[str, ...]
    """The names of its design parameters (``m``, ``n``; ``q``)."""
    interval_consequents: bool
    """Whether it takes interval consequents (A2-C1)."""
    reference: str
    """Where it is defined: the thesis's equation or the paper."""
    kernel: tuple[int, Callable[[Mapping[str, FloatArray]], tuple]]
    """(kernel code, the engine's parameters → (p, p′)): m, n for the m/n engines."""
    type1_only: bool = False
    """Whether it runs only type-1 rule bases (the weighted average)."""
    weights: Callable[..., FloatArray] | None = None
    """``φ(f, **params)`` with y = Σφⁱyⁱ (f stacked (..., 2, M)), for engines linear in the rule outputs; else None."""

    @property
    def linear(self) -> bool:
        """Whether the output is linear in the rule outputs (so consequents can be adapted)."""
        return self.weights is not None


def _crisp(fn: Callable[..., FloatArray]) -> Callable[..., FloatArray]:
    return lambda f_lower, f_upper, y_left, y_right, **p: fn(f_lower, f_upper, y_left, **p)


def _interval(fn: Callable[..., type_reduction.TypeReduced | wu_mendel.UncertaintyBounds]) -> Callable[..., FloatArray]:
    return lambda f_lower, f_upper, y_left, y_right: fn(f_lower, f_upper, y_left, y_right).y


def _has_kernel(name: str, engine: Engine) -> None:
    """Refuse an engine the compiled loop cannot run: a controller's tick is its kernel, so an engine
    must name one of the kernels' codes (a plugin's engine may reuse one, with its own parameter map);
    a new algorithm needs its branch in :mod:`mrrsim.fuzzy.kernels`, which a plugin cannot add."""
    kernel = getattr(engine, "kernel", None)
    if not (isinstance(kernel, tuple) and len(kernel) == 2 and kernel[0] in range(8) and callable(kernel[1])):
        raise ValueError(
            f"inference engine {name!r} has no compiled kernel: Engine.kernel must be (one of the codes T1, TSK1, "
            "TSK4, TSK5, KM, EKM, EIASC, WU_MENDEL of mrrsim.fuzzy.engines, a map of its parameters to (p, p′)); a "
            "new algorithm needs its branch in mrrsim/fuzzy/kernels.py"
        )


ENGINES: Registry[Engine] = Registry("inference engine", check=_has_kernel)
for _engine in (
    Engine("km", _interval(type_reduction.karnik_mendel), (), True, "Sec. 2.2, (2.22)", (KM, _none)),
    Engine("ekm", _interval(type_reduction.enhanced_karnik_mendel), (), True, "Wu & Mendel 2009", (EKM, _none)),
    Engine("eiasc", _interval(type_reduction.eiasc), (), True, "Wu & Nie 2011", (EIASC, _none)),
    Engine("wu_mendel", _interval(wu_mendel.wu_mendel), (), True, "(3.5)-(3.9)", (WU_MENDEL, _none)),
    Engine("tsk1", _crisp(closed_form.tsk1), (), False, "(3.25)", (TSK1, _none), weights=closed_form.tsk1_weights),
    Engine("tsk2", _crisp(closed_form.tsk2), ("q",), False, "(3.26)", (TSK5, _q), weights=closed_form.tsk2_weights),
    Engine("tsk3", _crisp(closed_form.tsk3), ("q",), False, "(3.27)", (TSK4, _q), weights=closed_form.tsk3_weights),
    Engine(
        "tsk4", _crisp(closed_form.tsk4), ("m", "n"), False, "(3.28)", (TSK4, _mn), weights=closed_form.tsk4_weights
    ),
    Engine(
        "tsk5", _crisp(closed_form.tsk5), ("m", "n"), False, "(3.29)", (TSK5, _mn), weights=closed_form.tsk5_weights
    ),
    Engine(  # for crisp consequents exactly TSK1, so TSK1's kernel
        "nie_tan",
        _crisp(closed_form.nie_tan),
        (),
        False,
        "Nie & Tan 2008",
        (TSK1, _none),
        weights=closed_form.tsk1_weights,
    ),  # fmt: skip
    Engine(
        "t1",
        lambda f_lower, f_upper, y_left, y_right: closed_form.weighted_average(f_lower, y_left),
        (),
        False,
        "(2.3)",
        (T1, _none),
        type1_only=True,
        weights=closed_form.weighted_average_weights,
    ),
):
    ENGINES.register(_engine.name, _engine)


def resolve_engine(name: str) -> Engine:
    """The engine called ``name``, with an error that lists the known ones.

    Parameters
    ----------
    name
        The engine's name.
    """
    return ENGINES.resolve(name)

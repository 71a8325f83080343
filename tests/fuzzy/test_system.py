"""FuzzySystem: engines through one interface, any batch shape, coverage errors and fallback."""

from __future__ import annotations

import numpy as np
import pytest

from mrrsim.fuzzy import (
    ENGINES,
    CoverageError,
    FuzzySystem,
    LinearConsequents,
    RuleBase,
    karnik_mendel,
    macvicar_whelan_rule_base,
    triangular,
    tsk5,
)
from mrrsim.fuzzy.macvicar_whelan import A1
from oracles import brute_force_interval

PARAMS = {"q": {"q": 0.4}, "m": {"m": 0.45, "n": 0.6}}


def _system(name, rule_base=None, **kw):
    rb = rule_base or macvicar_whelan_rule_base("t1" if name == "t1" else "it2")
    spec = ENGINES[name]
    params = PARAMS["q"] if "q" in spec.params else PARAMS["m"] if spec.params else {}
    return FuzzySystem(rb, name, **params, **kw)


@pytest.mark.parametrize("name", sorted(ENGINES))
def test_every_engine_evaluates_any_batch_shape(name):
    """Every registered engine on inputs of shape (3, 4, 2) gives (3, 4), equal to single calls."""
    x = np.random.default_rng(2).uniform(-1, 1, size=(3, 4, 2))
    system = _system(name)
    out = system.evaluate(x)
    assert out.shape == (3, 4) and np.all(np.isfinite(out))
    assert system.evaluate(x[1, 2]) == pytest.approx(out[1, 2], abs=1e-12)


@pytest.mark.parametrize("name", sorted(ENGINES))
def test_every_engine_evaluates_rows_each_with_its_own_sets_and_parameters(name):
    """Contract: a row-stacked rule base with a parameter per row (shape (B, 1) against inputs
    (B, J, 2)) gives each row exactly what that row's system alone gives."""
    spec = ENGINES[name]
    kinds = ["t1"] * 3 if spec.type1_only else ["it2", "t1", "it2"]
    fous = [0.2, 0.2, 0.05]
    bases = [macvicar_whelan_rule_base(k, fou=f, a1=np.roll(A1, b)) for b, (k, f) in enumerate(zip(kinds, fous))]
    values = {"m": [0.45, 0.1, 0.7], "n": [0.55, 0.6, 0.2], "q": [0.4, 0.9, 0.1]}
    params = {p: np.array(values[p])[:, None] for p in spec.params}
    stacked = RuleBase.stack_rows(bases)
    x = np.random.default_rng(6).uniform(-1, 1, size=(3, 2, 2))
    out = spec.output(*stacked.firing_interval(x), *stacked.rule_outputs(x), **params)
    for b, base in enumerate(bases):
        alone = FuzzySystem(base, name, **{p: values[p][b] for p in spec.params}).evaluate(x[b])
        np.testing.assert_allclose(out[b], alone, rtol=1e-12)


@pytest.mark.parametrize("name", sorted(ENGINES))
def test_linear_engines_weights_give_their_output(name):
    """Contract: an engine with ``weights`` is Σφⁱyⁱ for any rule outputs (checked on random ones);
    the KM family and the Wu–Mendel bounds are not linear, so they give none."""
    spec = ENGINES[name]
    assert spec.linear == (name not in ("km", "ekm", "eiasc", "wu_mendel"))
    if not spec.linear:
        return
    rng = np.random.default_rng(7)
    f_upper = rng.uniform(0.1, 1.0, (4, 9))
    f_lower = f_upper if spec.type1_only else f_upper * rng.uniform(0.2, 1.0, (4, 9))
    params = {p: rng.uniform(0.1, 0.9, (4,)) for p in spec.params}
    phi = spec.weights(np.stack([f_lower, f_upper], axis=-2), **params)
    for _ in range(3):
        y = rng.normal(size=(4, 9))
        np.testing.assert_allclose(np.sum(phi * y, axis=-1), spec.output(f_lower, f_upper, y, y, **params), rtol=1e-12)


def test_km_family_agree_and_match_brute_force():
    """KM, EKM and EIASC through the system equal (y_l + y_r)/2 (2.22) by brute force over 2^9 corners."""
    rb = macvicar_whelan_rule_base("it2")
    x = np.random.default_rng(3).uniform(-1, 1, size=(50, 2))
    km, ekm, eiasc = (FuzzySystem(rb, e).evaluate(x) for e in ("km", "ekm", "eiasc"))
    np.testing.assert_allclose(ekm, km, atol=1e-12)
    np.testing.assert_allclose(eiasc, km, atol=1e-12)
    f_lower, f_upper = rb.firing_interval(x)
    y, _ = rb.rule_outputs(x)
    for b in range(0, 50, 7):
        y_l, y_r = brute_force_interval(f_lower[b], f_upper[b], y[b])
        assert km[b] == pytest.approx((y_l + y_r) / 2, abs=1e-12)


def test_tsk5_system_is_4_7():
    """(4.7): u = m Σf̲ⁱuⁱ/Σf̲ⁱ + n Σf̄ⁱuⁱ/Σf̄ⁱ with uⁱ = aⁱ₁e + aⁱ₂ė."""
    rb = macvicar_whelan_rule_base("it2")
    x = np.array([0.35, -0.2])
    f_lower, f_upper = rb.firing_interval(x)
    a = rb.consequents.coefficients
    u = a[:, 1] * x[0] + a[:, 2] * x[1]
    expected = 0.001 * (f_lower @ u) / f_lower.sum() + 0.0012 * (f_upper @ u) / f_upper.sum()
    assert FuzzySystem(rb, "tsk5", m=0.001, n=0.0012)(x) == pytest.approx(expected, rel=1e-12)


def _narrow_base():
    """One input whose lower MF covers only (-0.5, 0.5) and upper only (-1, 1)."""
    from mrrsim.fuzzy import IntervalSet

    term = IntervalSet(triangular(-0.5, 0, 0.5), triangular(-1, 0, 1))
    return RuleBase([[term]], [[0]], LinearConsequents([[1.0, 2.0]]))


def test_uncovered_input_names_the_input():
    """Σf̲ = 0: the error gives the input value and its batch index; a NaN input is named as such."""
    system = FuzzySystem(_narrow_base(), "tsk5", m=0.5, n=0.5)
    with pytest.raises(CoverageError, match=r"input x = \[0\.75\] at batch index \(1,\)") as err:
        system.evaluate([[0.1], [0.75], [0.0]])
    assert err.value.indices == [(1,)]
    with pytest.raises(CoverageError, match="not finite"):
        system.evaluate([[np.nan]])


def test_upper_fallback_is_opt_in_and_documented_behaviour():
    """uncovered='upper': where Σf̲ = 0 the upper firing strengths stand in for the lower."""
    system = FuzzySystem(_narrow_base(), "tsk5", m=0.3, n=0.6, uncovered="upper")
    out = system.evaluate([[0.75], [0.2]])
    assert out[0] == pytest.approx((0.3 + 0.6) * (1 + 2 * 0.75))  # (m + n)·T1 of the upper MFs
    assert out[1] == pytest.approx(float(tsk5([0.6], [0.8], [1.4], 0.3, 0.6)))
    with pytest.raises(CoverageError):
        system.evaluate([[1.5]])  # outside the upper MF too


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(engine="tsk5"), r"takes parameters \['m', 'n'\]"),
        (dict(engine="tsk5", m=1.0, n=1.0, q=0.5), "takes parameters"),
        (dict(engine="bmm"), "unknown inference engine"),
        (dict(engine="t1"), "needs a rule base of T1 sets"),
        (dict(engine="km", uncovered="zero"), "uncovered must be"),
    ],
)
def test_bad_systems_raise(kwargs, message):
    """Missing or extra engine parameters, unknown engines, T1 engine on IT2 sets: clear errors."""
    with pytest.raises(ValueError, match=message):
        FuzzySystem(macvicar_whelan_rule_base("it2"), **kwargs)


def test_interval_consequents_need_a_km_family_engine():
    """A2-C1 consequents go only to KM-type engines; with one rule KM returns the consequent interval's centre."""
    rb = RuleBase([[triangular(-1, 0, 1)]], [[0]], LinearConsequents([[0.0, 1.0]], spreads=[[0.1, 0.0]]))
    with pytest.raises(ValueError, match="needs crisp consequents"):
        FuzzySystem(rb, "tsk5", m=0.5, n=0.5)
    out = FuzzySystem(rb, "km").evaluate([[0.5]])
    assert out[0] == pytest.approx(float(karnik_mendel([1.0], [1.0], [0.4], [0.6]).y))


def test_wrong_input_width_raises():
    """x must have n_inputs on its last axis."""
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 2\)"):
        _system("tsk5").evaluate(np.zeros((4, 3)))

"""Rule bases: firing intervals (2.18)–(2.19), consequents (2.1), and the 9-rule base of Sec. 4.2."""

from __future__ import annotations

import numpy as np
import pytest

from mrrsim.fuzzy import (
    FuzzySystem,
    Gaussian,
    GeneralizedBell,
    IntervalSet,
    LinearConsequents,
    RuleBase,
    gaussian_uncertain_std,
    macvicar_whelan_rule_base,
    triangular,
)
from mrrsim.fuzzy.macvicar_whelan import it2_terms

# Table 4.1, rows ė = NB, ZE, PB and columns e = NB, ZE, PB; NB = -1, ZE = 0, PB = +1.
TABLE_4_1 = {
    ("NB", "NB"): -1,
    ("NB", "ZE"): -1,
    ("NB", "PB"): 0,
    ("ZE", "NB"): -1,
    ("ZE", "ZE"): 0,
    ("ZE", "PB"): 1,
    ("PB", "NB"): 0,
    ("PB", "ZE"): 1,
    ("PB", "PB"): 1,
}  # (ė, e) -> u
CENTRE = {"NB": -1.0, "ZE": 0.0, "PB": 1.0}
# Sec. 4.2.3: rules 1-3 have e NB, 4-6 e ZE, 7-9 e PB; within each, ė NB, ZE, PB.
RULE_TERMS = [(e, de) for e in ("NB", "ZE", "PB") for de in ("NB", "ZE", "PB")]


@pytest.mark.parametrize("kind", ["it2", "t1"])
def test_macvicar_whelan_reproduces_the_nine_conditions(kind):
    """Sec. 4.2.3: with e_n, ė_n at the centre of rule i's terms, uⁱ = aⁱ₁e + aⁱ₂ė is Table 4.1's entry."""
    rb = macvicar_whelan_rule_base(kind)
    assert rb.n_rules == 9
    for i, (e, de) in enumerate(RULE_TERMS):
        names = [rb.term_names[0][rb.antecedents[i, 0]], rb.term_names[1][rb.antecedents[i, 1]]]
        assert names == [e, de], f"rule {i + 1}"
        y, _ = rb.rule_outputs(np.array([CENTRE[e], CENTRE[de]]))
        assert y[i] == pytest.approx(TABLE_4_1[(de, e)], abs=1e-12), f"rule {i + 1}"
    # The free parameters a¹₁, a¹₂, a⁴₁, a⁶₁, a⁸₂ (and all others) lie in [0, 1], Table 4.2.
    assert np.all((rb.consequents.coefficients >= 0) & (rb.consequents.coefficients <= 1))


def test_t1_controller_at_grid_points_is_table_4_1():
    """With T1 sets only rule i fires at its centre, so the T1 output there is Table 4.1's value."""
    system = FuzzySystem(macvicar_whelan_rule_base("t1"), "t1")
    for (de, e), u in TABLE_4_1.items():
        assert system.evaluate([CENTRE[e], CENTRE[de]]) == pytest.approx(u, abs=1e-12)


def test_it2_lower_mfs_cover_the_normalised_domain():
    """Every (e_n, ė_n) in [-1, 1]² fires some lower MF, so the engines never see Σf̲ = 0."""
    rb = macvicar_whelan_rule_base("it2")
    g = np.linspace(-1, 1, 201)
    x = np.stack(np.meshgrid(g, g), axis=-1)
    f_lower, f_upper = rb.firing_interval(x)
    assert f_lower.shape == (201, 201, 9)
    assert np.all(f_lower.sum(axis=-1) > 0)
    assert np.all(f_lower <= f_upper)


def test_firing_interval_equals_product_of_memberships_by_hand():
    """(2.18)-(2.19) with the product t-norm, computed term by term in a loop."""
    rb = macvicar_whelan_rule_base("it2")
    terms = it2_terms()
    x = np.array([[0.3, -0.55], [-0.9, 0.1], [1.0, 1.0]])
    f_lower, f_upper = rb.firing_interval(x)
    for b in range(len(x)):
        for i in range(9):
            s1, s2 = terms[rb.antecedents[i, 0]], terms[rb.antecedents[i, 1]]
            assert f_lower[b, i] == pytest.approx(float(s1.lower(x[b, 0]) * s2.lower(x[b, 1])))
            assert f_upper[b, i] == pytest.approx(float(s1.upper(x[b, 0]) * s2.upper(x[b, 1])))


def test_mixed_set_classes_and_minimum_tnorm():
    """Inputs with different MF families (T1 and IT2 mixed) and the minimum t-norm."""
    terms = [
        [gaussian_uncertain_std(-1.0, 0.4, 0.6), GeneralizedBell(1.0, 2.0, 1.0)],
        [triangular(-2, 0, 2), IntervalSet(triangular(0, 1, 2, 0.5), triangular(-0.5, 1, 2.5))],
    ]
    rules = [(0, 0), (0, 1), (1, 0), (1, 1)]
    rb = RuleBase(terms, rules, LinearConsequents(np.arange(12.0).reshape(4, 3)), tnorm="minimum")
    x = np.array([0.4, 0.7])
    f_lower, f_upper = rb.firing_interval(x)
    for i, (j, k) in enumerate(rules):
        lo = [terms[0][j].interval(x[0])[0], terms[1][k].interval(x[1])[0]]
        up = [terms[0][j].interval(x[0])[1], terms[1][k].interval(x[1])[1]]
        assert f_lower[i] == pytest.approx(float(min(lo))) and f_upper[i] == pytest.approx(float(min(up)))
    y, _ = rb.rule_outputs(x)
    assert y.tolist() == pytest.approx([0 + 0.4 + 1.4, 3 + 1.6 + 3.5, 6 + 2.8 + 5.6, 9 + 4.0 + 7.7])


def test_consequents_zero_order_and_interval():
    """(2.1) zero order, and interval coefficients [a - s, a + s] giving yⁱ ∓ (s₀ + Σ sⱼ|xⱼ|)."""
    zero = LinearConsequents.zero_order([1.0, -2.0])
    y_l, y_r = zero.outputs(np.zeros((5, 3)))
    assert y_l.tolist() == [1.0, -2.0] and y_r is y_l
    c = LinearConsequents([[1.0, 2.0, -1.0]], spreads=[[0.1, 0.5, 0.2]])
    y_l, y_r = c.outputs(np.array([2.0, -3.0]))
    assert float(y_l[0]) == pytest.approx(8.0 - 0.1 - 1.0 - 0.6)
    assert float(y_r[0]) == pytest.approx(8.0 + 0.1 + 1.0 + 0.6)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda t: RuleBase([t], [[0], [3]], LinearConsequents.zero_order([0.0, 1.0])), "rule 2 names term 3"),
        (lambda t: RuleBase([t], [[0]], LinearConsequents.zero_order([0.0, 1.0])), "2 consequents for 1 rules"),
        (lambda t: RuleBase([t], [[0]], LinearConsequents([[0.0, 1.0, 2.0]])), "2 slopes per rule"),
        (lambda t: RuleBase([t], [[0]], LinearConsequents.zero_order([0.0]), tnorm="max"), "unknown t-norm"),
        (lambda t: RuleBase([[Gaussian([0, 1], 1.0)]], [[0]], LinearConsequents.zero_order([0.0])), "single set"),
        (lambda t: LinearConsequents([[0.0, 1.0]], spreads=[[-1.0, 0.0]]), "spreads"),
    ],
)
def test_bad_rule_bases_raise(make, message):
    """Each malformed rule base is refused with a message that names what is wrong."""
    with pytest.raises(ValueError, match=message):
        make([Gaussian(0.0, 1.0)])


def test_stack_rows_evaluates_each_row_with_its_own_sets():
    """Row b of a stacked T1/IT2 base gives exactly the firing interval and rule outputs of base b
    alone (2.18)-(2.19), each with its own consequents."""
    t1, it2 = macvicar_whelan_rule_base("t1"), macvicar_whelan_rule_base("it2")
    own = macvicar_whelan_rule_base("t1", a1=np.linspace(-1, 1, 9), a2=np.arange(9.0))
    bases = [t1, it2, own]
    stacked = RuleBase.stack_rows(bases)
    x = np.random.default_rng(5).uniform(-1, 1, size=(3, 2, 2))
    lo, up = stacked.firing_interval(x)
    y, _ = stacked.rule_outputs(x)
    for b, base in enumerate(bases):
        want_lo, want_up = base.firing_interval(x[b])
        np.testing.assert_allclose(lo[b], want_lo, rtol=1e-15)
        np.testing.assert_allclose(up[b], want_up, rtol=1e-15)
        a = base.consequents.coefficients  # by hand: yⁱ = aⁱ₁e_n + aⁱ₂ė_n
        np.testing.assert_allclose(y[b], x[b, :, :1] * a[:, 1] + x[b, :, 1:] * a[:, 2], rtol=1e-14)
    other = RuleBase([[Gaussian(0.0, 1.0)]], [[0]], LinearConsequents.zero_order([1.0]))
    with pytest.raises(ValueError, match="differ only in their MF and consequent parameters"):
        RuleBase.stack_rows([t1, other])

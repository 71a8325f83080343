""".fis in and out against other tools: Debian's fuzzylite 6.0 (its own .fis importer and
evaluator, on files it wrote and on files mrrsim wrote), pyit2fls's IT2 TSK system (per type
reduction), the brute-force centroid where pyit2fls's EKM is not trusted, round trips, and the
errors for what mrrsim does not read."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from mrrsim.fuzzy import IntervalSet, LinearConsequents, RuleBase, Trapezoidal, triangular
from mrrsim.fuzzy.io import FuzzyFileError, SugenoSystem, format_fis, parse_fis, read_fis, write_fis
from fuzzylite_oracle import agrees_with_fuzzylite, fuzzylite, random_inputs
from oracles import brute_force_interval
from required_tools import fuzzylite_examples, module

DATA = Path(__file__).parents[1] / "data" / "fuzzy"


def _fuzzylite_wrote(tmp: Path, conjunction: str) -> Path:
    (tmp / "mixed.fll").write_text((DATA / "mixed.fll").read_text().replace("AlgebraicProduct", conjunction))
    fis = tmp / f"mixed-{conjunction}.fis"
    subprocess.run([fuzzylite(), "-i", str(tmp / "mixed.fll"), "-if", "fll", "-o", str(fis), "-of", "fis"], check=True)
    return fis


@pytest.mark.parametrize("conjunction", ["AlgebraicProduct", "Minimum"])
def test_files_fuzzylite_wrote_evaluate_as_fuzzylite_evaluates_them(tmp_path, conjunction):
    """Every input MF (gaussmf, gbellmf, trimf, gauss2mf, trapmf), constant and linear outputs, prod
    and min: fuzzylite writes the .fis of its own engine; at 10⁴ random inputs mrrsim's outputs equal
    fuzzylite's to 1e-9."""
    path = _fuzzylite_wrote(tmp_path, conjunction)
    fis = read_fis(path)
    assert fis.and_method == {"AlgebraicProduct": "prod", "Minimum": "min"}[conjunction]
    assert sorted({mf.kind for v in fis.inputs for mf in v.mfs}) == [
        "gauss2mf",
        "gaussmf",
        "gbellmf",
        "trapmf",
        "trimf",
    ]
    agrees_with_fuzzylite(fis, random_inputs(fis, 10_000, 1), tmp_path, path)


@pytest.mark.parametrize("name", ["linear_tip_calculator", "heart_disease_risk", "cubic_approximator"])
def test_fuzzylite_s_shipped_sugeno_examples_evaluate_as_fuzzylite_evaluates_them(tmp_path, name):
    """fuzzylite's own examples (written by fuzzylite 6.0, in Debian's package)."""
    path = fuzzylite_examples("takagi-sugeno/octave") / f"{name}.fis"
    fis = read_fis(path)
    agrees_with_fuzzylite(fis, random_inputs(fis, 10_000, 2), tmp_path, path)


def test_a_file_mrrsim_wrote_evaluates_in_fuzzylite_as_in_mrrsim(tmp_path):
    """The hand-written sample (±Inf shoulders, gbellmf, gauss2mf, mixed constant and linear outputs)
    written back by mrrsim, then imported and evaluated by fuzzylite."""
    fis = read_fis(DATA / "hand_type1.fis")
    agrees_with_fuzzylite(fis, random_inputs(fis, 10_000, 3), tmp_path)


def test_the_hand_written_sample_reads_as_its_text_says():
    """Comments, blank lines and odd spacing; the values a hand reads off the file: at
    x = (0.2, -0.5) rule 1 fires (0.6 − 0.2)/0.8 · 1 = 0.5, rule 2 0.5 · exp(−0.7²/0.72),
    rule 3 1/(1 + (0.8/0.7)^5) · 1 and rule 4 that · exp(−0.7²/0.72)."""
    fis = read_fis(DATA / "hand_type1.fis")
    assert [v.name for v in fis.inputs] == ["error", "rate"] and fis.inputs[1].range == (-2.0, 2.0)
    assert fis.inputs[0].mfs[0].params == (-np.inf, -np.inf, -0.2, 0.6)
    x1, x2 = 0.2, -0.5
    neg, pos = 0.5, 1 / (1 + (0.8 / 0.7) ** 5)
    slow, fast = 1.0, np.exp(-(0.7**2) / (2 * 0.36))
    f = np.array([neg * slow, neg * fast, pos * slow, pos * fast])
    y = np.array([1.5 * x1 - 0.25 * x2 + 0.1, 0.0, 0.0, -0.75 * x1 + 0.5 * x2 - 0.3])
    assert fis.evaluate([x1, x2]) == pytest.approx(f @ y / f.sum(), rel=1e-14)


def _pyit2fls_system(fis: SugenoSystem, algorithm: str):
    """pyit2fls's IT2 TSK system with the sets the type-2 sample's text describes (upper MF, and the
    lower MF as the text's scale and lag give it, written out here by hand)."""
    p = module("pyit2fls")

    def it2(mf):
        scale, lag_left, lag_right = (mf.lower + mf.lower[1:])[:3]
        q = mf.params
        if mf.kind == "trimf":
            a, b, c = q
            return (p.tri_mf, [a, b, c, 1.0], p.tri_mf, [a + lag_left * (b - a), b, c - lag_right * (c - b), scale])
        if mf.kind == "trapmf":
            a, b, c, d = q
            lower = [a + lag_left * (b - a), b, c, d - lag_right * (d - c), scale]
            return (p.trapezoid_mf, [a, b, c, d, 1.0], p.trapezoid_mf, lower)
        if mf.kind == "gaussmf":
            return (p.gaussian_mf, [q[1], q[0], 1.0], p.gaussian_mf, [q[1], q[0], scale])
        return (p.gbell_mf, [*q, 1.0], p.gbell_mf, [*q, scale])

    system = p.IT2TSK(p.product_t_norm, p.max_s_norm)
    system.algorithm = getattr(p, f"{algorithm}_algorithm")
    sets = []
    for k, variable in enumerate(fis.inputs):
        system.add_input_variable(f"x{k}")
        domain = np.linspace(*variable.range, 11)
        sets.append([p.IT2FS(domain, *it2(mf)) for mf in variable.mfs])
    system.add_output_variable("y")
    for rule in fis.rules:
        q = fis.output.mfs[rule.consequent - 1].params
        coefficients = {"const": q[-1], **{f"x{k}": (q[k] if len(q) > 1 else 0.0) for k in range(len(fis.inputs))}}
        system.add_rule([(f"x{k}", sets[k][i - 1]) for k, i in enumerate(rule.antecedent)], [("y", coefficients)])
    return system


@pytest.mark.parametrize(("method", "algorithm"), [("karnikmendel", "KM"), ("eiasc", "EIASC")])
def test_the_type_2_sample_evaluates_as_pyit2fls_with_the_same_sets(method, algorithm):
    """pyit2fls's IT2 TSK system (its own MFs, t-norm and type reduction) with the sets the file
    carries: equal outputs at 2000 random inputs to 1e-9."""
    module("pyit2fls")
    text = (DATA / "hand_type2.fis").read_text().replace("'karnikmendel'", f"'{method}'")
    fis = parse_fis(text, "hand_type2.fis")
    system = _pyit2fls_system(fis, algorithm)
    x = random_inputs(fis, 2000, 4)
    expected = [system.evaluate({"x0": a, "x1": b})["y"] for a, b in x]
    np.testing.assert_allclose(fis.evaluate(x), expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize("method", ["ekm", "iasc", "karnikmendel", "eiasc"])
def test_every_type_reduction_method_gives_the_brute_force_centroid(method):
    """pyit2fls's EKM gives other end points than the exact ones on some inputs (592 of 2000 random
    inputs of this sample, by up to 0.047), so EKM, and every other method (IASC included), is held to the
    brute force over all 2^M corners instead: the output is the mean of its end points, as
    MathWorks defines a type-2 Sugeno output."""
    text = (DATA / "hand_type2.fis").read_text().replace("'karnikmendel'", f"'{method}'")
    fis = parse_fis(text, "hand_type2.fis")
    base = fis.rule_base()
    x = random_inputs(fis, 500, 5)
    f_lower, f_upper = base.firing_interval(x)
    y, _ = base.rule_outputs(x)
    expected = [np.mean(brute_force_interval(lo, up, yy)) for lo, up, yy in zip(f_lower, f_upper, y)]
    np.testing.assert_allclose(fis.evaluate(x), expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", ["hand_type1.fis", "hand_type2.fis"])
def test_read_write_read_is_the_identity_and_write_read_evaluates_the_same(name, tmp_path):
    fis = read_fis(DATA / name)
    again = read_fis(write_fis(fis, tmp_path / name))
    assert again == fis
    assert format_fis(again) == format_fis(fis)
    x = random_inputs(fis, 1000, 6)
    np.testing.assert_array_equal(again.evaluate(x), fis.evaluate(x))


def test_a_file_fuzzylite_wrote_round_trips(tmp_path):
    fis = read_fis(_fuzzylite_wrote(tmp_path, "AlgebraicProduct"))
    assert parse_fis(format_fis(fis)) == fis


def _base(interval: bool) -> RuleBase:
    """A 2 × 2 base of trapezoids (shoulders, a triangle) with first-order consequents."""
    t1 = [Trapezoidal(-np.inf, -np.inf, -0.25, 0.5), triangular(-0.5, 0.25, 1.5)]
    if interval:
        terms = [
            IntervalSet(Trapezoidal(-np.inf, -np.inf, -0.25, 0.375, 0.75), t1[0]),
            IntervalSet(triangular(-0.25, 0.25, 1.0, 0.5), t1[1]),
        ]
    else:
        terms = t1
    consequents = LinearConsequents([[0.5, 1.0, -1.0], [0.0, 2.0, 0.5], [-1.0, 0.25, 0.0], [1.5, -0.5, 1.0]])
    return RuleBase([terms, terms], [[0, 0], [0, 1], [1, 0], [1, 1]], consequents)


@pytest.mark.parametrize(("interval", "engine"), [(False, "t1"), (True, "km"), (True, "eiasc")])
def test_an_mrrsim_rule_base_written_and_read_back_evaluates_the_same(interval, engine, tmp_path):
    from mrrsim.fuzzy import FuzzySystem

    base = _base(interval)
    fis = SugenoSystem.from_rule_base(
        base, engine, "exported", [("e", (-1.0, 1.0)), ("de", (-1.0, 1.0))], ("u", (-5.0, 5.0))
    )
    again = read_fis(write_fis(fis, tmp_path / "exported.fis"))
    x = np.random.default_rng(7).uniform(-1, 1, (2000, 2))
    np.testing.assert_allclose(again.evaluate(x), FuzzySystem(base, engine).evaluate(x), rtol=0, atol=1e-12)


def test_an_engine_or_set_matlab_cannot_express_is_refused_by_name():
    with pytest.raises(FuzzyFileError, match="engine 'tsk5' has no .fis form"):
        SugenoSystem.from_rule_base(_base(True), "tsk5", "x", [("e", (-1, 1)), ("de", (-1, 1))], ("u", (-1, 1)))
    from mrrsim.fuzzy import VShape

    base = RuleBase([[VShape(0.0, 1.0)]], [[0]], LinearConsequents.zero_order([1.0]))
    with pytest.raises(FuzzyFileError, match="MATLAB's .fis has no VShape"):
        SugenoSystem.from_rule_base(base, "t1", "x", [("e", (-1, 1))], ("u", (-1, 1)))


@pytest.mark.parametrize(
    ("name", "line", "feature"),
    [
        ("bad_weight.fis", 23, "rule weight"),
        ("bad_params.fis", 14, "trimf takes 3 parameters, got 2"),
        ("bad_type.fis", 14, "input MF type 'sigmf' is not supported"),
        ("bad_dontcare.fis", 23, "don't-care antecedents"),
        ("bad_range.fis", 12, "Range must be"),
        ("bad_mamdani.fis", 3, "Type='mamdani' is not supported"),
        ("bad_wtsum.fis", 8, "DefuzzMethod='wtsum' is not supported"),
    ],
)
def test_a_malformed_or_unsupported_file_fails_naming_its_line_and_feature(name, line, feature):
    with pytest.raises(FuzzyFileError, match=rf"{name}:{line}: .*{feature}"):
        read_fis(DATA / name)


@pytest.mark.parametrize(
    ("edit", "feature"),
    [
        (("1 1, 1 (1) : 1", "1 1, 1 (1) : 2"), "OR rules are not supported"),
        (("1 1, 1 (1) : 1", "-1 1, 1 (1) : 1"), "NOT antecedents"),
        (("[0.8 -0.5]", "[0.8 -0.5],[0.9 0.1]"), "has a lower MF in a type-1 system"),
        (("[0.6 0.2 0.6 1.1]", "[0.6 0.2 0.4 1.1]"), "gauss2mf with two widths"),
        (("NumMFs=3", "NumMFs=4"), "NumMFs=4 but numbers its MFs"),
        (("NumOutputs=1", "NumOutputs=2"), "one output"),
    ],
)
def test_other_refusals_name_the_line(edit, feature):
    text = (DATA / "hand_type1.fis").read_text().replace(*edit, 1)
    with pytest.raises(FuzzyFileError, match=rf"sample:\d+: .*{feature}"):
        parse_fis(text, "sample")


def test_a_smooth_lower_mf_with_a_lag_is_refused():
    text = (DATA / "hand_type2.fis").read_text().replace("[0.7 -0.6],[0.6 0]", "[0.7 -0.6],[0.6 0.2]")
    with pytest.raises(FuzzyFileError, match=r"sample:\d+: .*lower gaussmf with lag > 0 is not representable"):
        parse_fis(text, "sample")


def _read_export_read(path: Path, tmp_path: Path) -> tuple[SugenoSystem, SugenoSystem]:
    read = read_fis(path)
    return read, read_fis(write_fis(read, tmp_path / path.name, comment="round trip"))


@pytest.mark.parametrize("name", ["linear_tip_calculator", "heart_disease_risk", "cubic_approximator"])
def test_fuzzylite_s_examples_read_written_and_read_again_are_the_same_system(tmp_path, name):
    """Every name (system, variables, MFs), range, parameter, rule and method as fuzzylite wrote it."""
    path = fuzzylite_examples("takagi-sugeno/octave") / f"{name}.fis"
    read, again = _read_export_read(path, tmp_path)
    assert again == read
    text = path.read_text()  # the names as the file spells them, not renumbered
    assert f"Name='{read.name}'" in text and all(f"'{mf.name}':" in text for mf in read.output.mfs)


def test_export_fis_of_a_rules_file_controller_writes_the_file_s_own_system(tmp_path):
    """mrrsim export-fis of examples/fuzzy/'s controller: its MF names (not r1, r2, …), system name
    and output range as the file has them, so that reading the export gives the file's system."""
    from mrrsim.cli import main

    examples = Path(__file__).parents[2] / "examples" / "fuzzy"
    read, again = _read_export_read(examples / "controller_it2.fis", tmp_path)
    assert again == read
    out = tmp_path / "mine.fis"
    assert main(["export-fis", str(examples / "rules_file.yaml"), "--controller", "mine", "--out", str(out)]) == 0
    assert read_fis(out) == read
    assert [mf.name for mf in read.output.mfs] != [f"r{i + 1}" for i in range(len(read.output.mfs))]  # the check can fail


def test_export_fis_of_a_built_in_controller_names_it_without_spaces(tmp_path):
    from mrrsim.cli import main
    from mrrsim.resources import configs_dir

    out = tmp_path / "t1.fis"
    assert main(["export-fis", str(configs_dir() / "paper_handtuned.yaml"), "--controller", "T1 fixed", "--out", str(out), "--set", "controllers.1.engine=t1"]) == 0
    assert "Name='T1_fixed'" in out.read_text() and read_fis(out).name == "T1_fixed"

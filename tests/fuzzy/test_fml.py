"""IEEE 1855 FML in and out: a hand-written JFML-style TSK file against a hand calculation, round
trips, the same system through .fis and fuzzylite, and the refusals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mrrsim.fuzzy.io import FuzzyFileError, format_fml, parse_fml, read_fis, read_fml, read_system, write_fis
from fuzzylite_oracle import agrees_with_fuzzylite, random_inputs

DATA = Path(__file__).parents[1] / "data" / "fuzzy"
SAMPLE = DATA / "tipper_tsk.xml"


def test_the_sample_evaluates_as_a_hand_reads_it():
    """At food = 4, service = 2: rancid (5.5 − 4)/4.5 = 1/3, fine (4 − 2)/3 = 2/3, delicious 0; poor 1,
    good exp(−16/12.5). The order-1 terms' first tskValue is the constant (JFML)."""
    system = read_fml(SAMPLE)
    assert [v.name for v in system.inputs] == ["food", "service"] and system.and_method == "prod"
    food, service = 4.0, 2.0
    rancid, fine, poor, good = 1 / 3, 2 / 3, 1.0, np.exp(-16 / 12.5)
    cheap, average, generous = 1.9 + 0.5 * food + 0.25 * service, 12.5, 6.0 + 1.3 * food + 1.0 * service
    f = np.array([rancid * poor, good * rancid, fine * poor, fine * good])
    y = np.array([cheap, average, average, generous])
    assert system.evaluate([food, service]) == pytest.approx(f @ y / f.sum(), rel=1e-14)


def test_read_write_read_is_the_identity(tmp_path):
    system = read_fml(SAMPLE)
    again = parse_fml(format_fml(system), "again.xml")
    assert again == system
    assert read_system(write_fis(again, tmp_path / "tipper.fis")) == system  # the same system as .fis


def test_the_sample_written_as_fis_evaluates_in_fuzzylite_as_in_mrrsim(tmp_path):
    system = read_fml(SAMPLE)
    agrees_with_fuzzylite(system, random_inputs(system, 10_000, 8), tmp_path)


def test_a_fis_system_written_as_fml_evaluates_the_same():
    """hand_type1.fis without its gbellmf and gauss2mf (FML has neither): trapezoids, a shoulder, a Gaussian."""
    text = (DATA / "hand_type1.fis").read_text()
    text = text.replace("'gbellmf' , [0.7  2.5   1]", "'trimf',[-0.5 0.4 1.5]").replace(
        "'gauss2mf',[0.6 0.2 0.6 1.1]", "'gaussmf',[0.6 0.7]"
    )
    from mrrsim.fuzzy.io import parse_fis

    system = parse_fis(text, "edited.fis")
    again = parse_fml(format_fml(system), "edited.xml")
    assert again == system
    x = random_inputs(system, 1000, 9)
    np.testing.assert_array_equal(again.evaluate(x), system.evaluate(x))


@pytest.mark.parametrize(
    ("edit", "feature"),
    [
        (
            (
                'connector="and" weight="1.0">\n            <antecedent>\n                <clause><variable>food',
                'connector="or" weight="1.0">\n            <antecedent>\n                <clause><variable>food',
            ),
            "connector='or' rules are not supported",
        ),
        (
            ('name="rule1" connector="and" weight="1.0"', 'name="rule1" connector="and" weight="0.5"'),
            "weight=0.5 is not supported",
        ),
        (
            ('<fuzzyTerm name="fine" complement="false">', '<fuzzyTerm name="fine" complement="true">'),
            "complement terms are not supported",
        ),
        (("<gaussianShape", "<piShape"), "shape <piShape> is not supported"),
        (('combination="WA"', 'combination="SUM"'), "combination='SUM' is not supported"),
        (
            (
                '<clause><variable>service</variable><term>poor</term></clause>\n            </antecedent>\n            <tskConsequent><tskThen><tskClause><variable>tip</variable><term>cheap</term></tskClause></tskThen></tskConsequent>\n        </tskRule>\n        <tskRule name="rule2"',
                '</antecedent>\n            <tskConsequent><tskThen><tskClause><variable>tip</variable><term>cheap</term></tskClause></tskThen></tskConsequent>\n        </tskRule>\n        <tskRule name="rule2"',
            ),
            "missing \\['service'\\]",
        ),
        (("</fuzzySystem>", "</fuzzySystm>"), "not well-formed XML"),
    ],
)
def test_what_mrrsim_cannot_represent_is_refused_naming_the_element(edit, feature):
    text = SAMPLE.read_text()
    assert edit[0] in text
    with pytest.raises(FuzzyFileError, match=rf"sample.xml.*{feature}"):
        parse_fml(text.replace(*edit, 1), "sample.xml")


def test_a_type_2_or_bell_system_has_no_fml_form():
    with pytest.raises(FuzzyFileError, match="IEEE 1855 FML has no type-2 systems"):
        format_fml(read_fis(DATA / "hand_type2.fis"))
    with pytest.raises(FuzzyFileError, match="term 'pos' \\(gbellmf\\) has no FML shape"):
        format_fml(read_fis(DATA / "hand_type1.fis"))


def test_a_file_s_format_comes_from_its_suffix(tmp_path):
    assert read_system(SAMPLE) == read_fml(SAMPLE)
    path = Path(tmp_path / "x.json")
    path.write_text("{}")
    with pytest.raises(FuzzyFileError, match="is .fis \\(MATLAB\\) or .xml/.fml"):
        read_system(path)


JFML_PENDULUM = DATA / "jfml" / "GeneratedInvertedPendulumExampleOUT_TSK.xml"


def test_a_file_jfml_wrote_reads_as_its_text_says():
    """JFML's own inverted-pendulum TSK output (tests/data/fuzzy/jfml/README.md): its 19 AND rules
    over both inputs with MIN, seven terms per input, five order-0 outputs."""
    system = read_fml(JFML_PENDULUM)
    assert system.name == "invertedPendulum - TSK" and system.and_method == "min"
    assert [v.name for v in system.inputs] == ["Angle", "ChangeAngle"]
    assert all(v.range == (0.0, 255.0) and len(v.mfs) == 7 for v in system.inputs)
    assert [mf.name for mf in system.output.mfs] == ["very negative", "negative", "zero", "positive", "very positive"]
    assert len(system.rules) == 19


@pytest.mark.parametrize(
    "angle, change, expected",
    [
        (128.0, 128.0, 128.0),  # only rule 10 (zero, zero) fires, at 1: Force = zero's 128
        (108.0, 128.0, 108.0),  # rules 5 (negative, zero) and 10 (zero, zero) at 0.5 each: (88 + 128) / 2
        # Angle 98: negative 0.75, zero 0.25, "very negative or negative" 0.75; ChangeAngle 118:
        # negative 0.25, zero 0.75, "very negative or negative" 0.25. MIN: rule 1 0.25 (→ 48), rule 5
        # 0.75 (→ 88), rule 9 0.25 (→ 88), rule 10 0.25 (→ 128): (12 + 66 + 22 + 32) / 1.5 = 88.
        (98.0, 118.0, 88.0),
    ],
)
def test_a_file_jfml_wrote_evaluates_as_a_hand_calculates_it(angle, change, expected):
    assert read_fml(JFML_PENDULUM).evaluate([angle, change]) == pytest.approx(expected, rel=1e-14)


def test_a_file_jfml_wrote_evaluates_in_fuzzylite_as_in_mrrsim(tmp_path):
    system = read_fml(JFML_PENDULUM)
    agrees_with_fuzzylite(system, random_inputs(system, 10_000, 9), tmp_path)

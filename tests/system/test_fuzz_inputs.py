"""scripts/fuzz_inputs.py at CI size: mutants of valid inputs to identify, calibrate (through
validate), export-c, export-fis, fis and tune each end with exit 0 or a one-message refusal, never
a traceback or a hang. The full size (100 mutants a target) is ``python scripts/fuzz_inputs.py``
(docs/getting-started.md gives its counts)."""

from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from fuzz_inputs import TARGETS, refusal_problem, run_mutant, summary  # noqa: E402

#: Mutants per target in CI: about a minute on two workers.
CI_MUTANTS = {"identify": 8, "calibrate": 15, "export-c": 15, "export-fis": 15, "fis": 20, "tune": 6}


@pytest.mark.parametrize("target", TARGETS, ids=[t.name for t in TARGETS])
def test_each_seed_is_valid_input(target):
    """The unmutated input runs (exit 0): the mutants start from something that works."""
    outcome = run_mutant(target, None, timeout=120)
    assert outcome.code == 0 and outcome.problem is None, outcome.stderr


@pytest.mark.slow
@pytest.mark.parametrize("target", TARGETS, ids=[t.name for t in TARGETS])
def test_every_mutant_exits_0_or_refuses_in_one_message(target):
    rng = random.Random(f"ci-{target.name}")
    outcomes = [run_mutant(target, rng, timeout=60) for _ in range(CI_MUTANTS[target.name])]
    assert not [o for o in outcomes if o.problem], summary(outcomes)
    assert any(o.code != 0 for o in outcomes)  # the mutants do reach the refusals


def test_the_judge_can_refuse():
    assert refusal_problem("mrrsim tune: a.yaml: budget: Input should be an integer\n", "tune") is None
    assert refusal_problem("mrrsim tune: a.yaml: x: bad\na.yaml: y: bad\n", "tune") is None  # two wrong keys
    assert refusal_problem("usage: mrrsim fis ...\nmrrsim fis: error: the following arguments are required: file\n", "fis") is None
    assert "traceback" in refusal_problem("Traceback (most recent call last):\n  File ...\nValueError: x\n", "fis")
    assert refusal_problem("mrrsim fis: bad\nKeyError: 'x'\n", "fis").startswith("a line that is neither")
    assert refusal_problem("", "fis") == "a non-zero exit with nothing on stderr"

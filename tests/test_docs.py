"""Docs that are generated from code must match it."""

from pathlib import Path

from mrrsim.config.reference import reference_markdown

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_config_reference_is_current():
    """docs/config-reference.md is what scripts/build_docs.py writes from today's models."""
    assert (DOCS / "config-reference.md").read_text() == reference_markdown(), "stale: run scripts/build_docs.py"


def test_config_reference_covers_every_section():
    text = reference_markdown()
    for section in (
        "ExperimentConfig",
        "SimConfig",
        "TuningConfig",
        "VaryingFuzzyController",
        "RobotDescription",
        "JointParams",
        "Mount",
    ):
        assert f"## {section}" in text
    assert "| `control_period` | float | `0.01` | > 0, ≤ 1.0 |" in text

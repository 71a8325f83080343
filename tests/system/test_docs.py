"""Docs that are generated from code must match it."""

from pathlib import Path

from mrrsim.analysis.errata import errata_markdown
from mrrsim.config.reference_page import reference_markdown

DOCS = Path(__file__).resolve().parents[2] / "docs"


def test_config_reference_is_current():
    """docs/config-reference.md is what scripts/build_docs.py writes from today's models."""
    assert (DOCS / "config-reference.md").read_text() == reference_markdown(), "stale: run scripts/build_docs.py"


def test_thesis_errata_is_current_and_linked_from_the_home_page_and_the_thesis_page():
    """docs/thesis-errata.md is what scripts/build_docs.py writes, with the audit's cells in it."""
    text = (DOCS / "thesis-errata.md").read_text()
    assert text == errata_markdown(), "stale: run scripts/build_docs.py"
    assert "| Table 4.4 (perpendicular) | T1 varying, joint 2 | PIm | 8.34 | 10.16 |" in text
    for page in ("index.md", "thesis.md"):
        assert "](thesis-errata.md)" in (DOCS / page).read_text(), page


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

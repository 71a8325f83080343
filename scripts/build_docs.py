"""Regenerate docs/config-reference.md from the pydantic config models,
docs/foxglove_layout.json, the Foxglove layout of the paper suite's runs, and
docs/thesis-errata.md from mrrsim.analysis.errata and the arithmetic audit.

python scripts/build_docs.py
"""

from __future__ import annotations

from pathlib import Path

from mrrsim.analysis.errata import errata_markdown
from mrrsim.config import load_experiment
from mrrsim.config.reference_page import reference_markdown
from mrrsim.experiment.recording import layout_json
from mrrsim.experiment.suite import plan
from mrrsim.resources import configs_dir

DOCS = Path(__file__).resolve().parent.parent / "docs"


def paper_layout() -> str:
    """The Foxglove layout that ``mrrsim run configs/paper.yaml`` writes into its run directory."""
    _, batches = plan(load_experiment(configs_dir() / "paper.yaml"))
    return layout_json([m for batch in batches for m in batch.models])


def main() -> None:
    DOCS.mkdir(exist_ok=True)
    for name, text in (
        ("config-reference.md", reference_markdown()),
        ("foxglove_layout.json", paper_layout()),
        ("thesis-errata.md", errata_markdown()),
    ):
        (DOCS / name).write_text(text)
        print(f"wrote {DOCS / name}")


if __name__ == "__main__":
    main()

"""Regenerate docs/config-reference.md from the pydantic config models.

python scripts/build_docs.py
"""

from __future__ import annotations

from pathlib import Path

from mrrsim.config.reference import reference_markdown

TARGET = Path(__file__).resolve().parent.parent / "docs" / "config-reference.md"


def main() -> None:
    TARGET.parent.mkdir(exist_ok=True)
    TARGET.write_text(reference_markdown())
    print(f"wrote {TARGET}")


if __name__ == "__main__":
    main()

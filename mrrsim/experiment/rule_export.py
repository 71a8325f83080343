"""A fuzzy controller of an experiment config written out as a MATLAB .fis or IEEE 1855 FML file.

What is written is the controller's y(e_n, ė_n) with its effective tuning (the shared block with
its own overrides); the file's leading comment says how the law uses it (the normalisation ranges,
K_u) and, for a varying controller, that the consequents are Θ₀.
"""

from __future__ import annotations

import re
from pathlib import Path

from mrrsim.config import ExperimentConfig
from mrrsim.fuzzy.io import write_system


def file_stem(label: str) -> str:
    """A controller's name as the stem of a file given to the user (``best-IT2-fixed-tuned.fis``,
    ``mrrsim export-fis``'s default): its case and dots kept, runs of other characters one ``-``,
    as the user reads and types it. mrrsim's own recordings and figures are named by
    :func:`mrrsim.record.slug` (lower case, ``_``), which a viewer's entity paths share."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", label).strip("-")


def export_controller(config: ExperimentConfig, name: str, path: str | Path) -> Path:
    """Write the fuzzy controller ``name`` of ``config`` to ``path`` (.fis, or .xml/.fml for FML).
    A ValueError names what cannot be written: an unknown controller, one without a rule base, an
    engine or set the format cannot express."""
    cfg = next((c for c in config.controllers if c.name == name), None)
    if cfg is None:
        raise ValueError(f"no controller {name!r}; the config has {[c.name for c in config.controllers]}")
    if not hasattr(cfg, "sugeno_system"):
        raise ValueError(f"controller {name!r} ({cfg.type}) has no fuzzy rule base to export")
    system, note = cfg.sugeno_system(cfg.tuned(config.tuning))
    return write_system(system, path, note)

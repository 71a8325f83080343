"""Run directories under logs/, and the provenance results.json carries."""

from __future__ import annotations

import datetime as dt
import platform
import re
import subprocess
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

import mrrsim


def slug(text: str) -> str:
    """A file-name-safe lower-case form of a label: ``"IT2 fixed"`` -> ``"it2_fixed"``.

    Parameters
    ----------
    text
        A label.
    """
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_").lower()


def new_run_dir(root: Path, name: str) -> Path:
    """``root/<UTC timestamp>-<name>``, created empty; a clash gets ``-2``, ``-3``, … (never reused).

    Parameters
    ----------
    root
        The directory it is made in (``logs``).
    name
        The experiment's name.
    """
    stamp = dt.datetime.now(dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    root.mkdir(parents=True, exist_ok=True)
    for suffix in ["", *(f"-{i}" for i in range(2, 1000))]:
        path = root / f"{stamp}-{name}{suffix}"
        try:
            path.mkdir()
            return path
        except FileExistsError:
            continue
    raise RuntimeError(f"no free run directory for {name!r} under {root}")


def git_commit() -> str:
    """The commit of the mrrsim checkout, or 'unknown' (an installed copy outside git)."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(mrrsim.__file__).parent,
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() if out.returncode == 0 else "unknown"


def provenance(seed: int) -> dict[str, Any]:
    """The versions behind a run (mrrsim, mujoco, numpy, Python, the git commit where there is one) and its
    seed, as ``results.json`` and the recordings' metadata hold them.

    Parameters
    ----------
    seed
        The experiment's seed.
    """
    return {
        "mrrsim": mrrsim.__version__,
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "git_commit": git_commit(),
        "seed": seed,
        "utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"),
    }

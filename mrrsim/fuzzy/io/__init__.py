"""Fuzzy systems in and out of files: MATLAB ``.fis`` (:mod:`~mrrsim.fuzzy.io.fis`) and IEEE 1855
FML (:mod:`~mrrsim.fuzzy.io.fml`), both read into and written from one
:class:`~mrrsim.fuzzy.io.sugeno.SugenoSystem`."""

from __future__ import annotations

from pathlib import Path

from mrrsim.fuzzy.io.fis import format_fis, parse_fis, read_fis, write_fis
from mrrsim.fuzzy.io.fml import format_fml, parse_fml, read_fml, write_fml
from mrrsim.fuzzy.io.sugeno import FuzzyFileError, Membership, Rule, SugenoSystem, Variable

#: File suffixes and their formats' parsers (text, source) → SugenoSystem.
PARSERS = {".fis": parse_fis, ".xml": parse_fml, ".fml": parse_fml}
#: File suffixes and their formats' writers (system, path, comment) → path.
WRITERS = {".fis": write_fis, ".xml": write_fml, ".fml": write_fml}


def parse_system(text: str, source: str) -> SugenoSystem:
    """The system in ``text``, read as ``source``'s suffix says (.fis, or .xml/.fml for FML).

    Parameters
    ----------
    text
        The file's text.
    source
        Its file name, whose suffix says the format.
    """
    return PARSERS[_format(source)](text, source)


def _format(path: str | Path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in PARSERS:
        raise FuzzyFileError(f"{path}: a fuzzy-system file is .fis (MATLAB) or .xml/.fml (IEEE 1855 FML)")
    return suffix


def read_system(path: str | Path) -> SugenoSystem:
    """The system in the file at ``path`` (.fis, or .xml/.fml for FML).

    Parameters
    ----------
    path
        A ``.fis``, ``.xml`` or ``.fml`` file.
    """
    return parse_system(Path(path).read_text(), str(path))


def write_system(system: SugenoSystem, path: str | Path, comment: str = "") -> Path:
    """Write ``system`` to ``path`` in the format its suffix names (.fis, or .xml/.fml for FML).

    Parameters
    ----------
    system
        The system.
    path
        The file to write: ``.fis``, ``.xml`` or ``.fml``.
    comment
        Text written first, as the format's comment.
    """
    return WRITERS[_format(path)](system, path, comment)


__all__ = [
    "FuzzyFileError",
    "Membership",
    "PARSERS",
    "Rule",
    "SugenoSystem",
    "Variable",
    "format_fis",
    "format_fml",
    "parse_fis",
    "parse_fml",
    "parse_system",
    "read_fis",
    "read_fml",
    "read_system",
    "write_fis",
    "write_fml",
    "write_system",
    "WRITERS",
]

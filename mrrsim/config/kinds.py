"""Which kind of config a document is, told by the keys only that kind has."""

from __future__ import annotations

from typing import Any

KINDS = ("experiment", "sweep", "tune", "calibrate", "stability", "robustness", "identify")
"""Every kind of config a command reads: ``run``, ``sweep``, ``tune``, ``calibrate``, ``stability``,
``robustness``, ``identify``."""

#: A key that only the kind has, in the order they are tried (a sweep and a study both name a
#: ``base``; an experiment's controllers and a study's differ by ``budget``).
_MARKS = (
    ("axes", "sweep"),
    ("tolerance", "calibrate"),
    ("budget", "tune"),
    ("held_out", "tune"),
    ("recordings", "identify"),
    ("robots", "experiment"),
    ("controllers", "experiment"),
    ("function", "robustness"),
    ("plant", "robustness"),
    ("kind", "stability"),
)


def config_kind(data: Any) -> str | None:
    """The kind of the config document ``data`` (one of :data:`KINDS`), or None if its keys do not say."""
    if isinstance(data, dict):
        for key, kind in _MARKS:
            if key in data:
                return kind
    return None

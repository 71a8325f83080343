"""Each finished point of a sweep as ``points/<key>.json``, written atomically
(:func:`~mrrsim.record.files.write_atomic`), so that an interrupted sweep leaves only whole files and
a re-run skips what is there."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mrrsim.record.files import write_atomic
from mrrsim.sweep.points import Point


class PointStore:
    def __init__(self, directory: Path) -> None:
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.directory / f"{key}.json"

    def load(self, key: str) -> dict[str, Any] | None:
        """The stored record of ``key``, or None if there is none (or only a torn write)."""
        try:
            return json.loads(self.path(key).read_text())
        except (OSError, json.JSONDecodeError):
            return None

    @staticmethod
    def record(point: Point, parts: list[dict[str, Any]]) -> dict[str, Any]:
        """A point's record from its parts' results: every run, and ``status`` "failed" with the
        first reason if a batch raised or any run failed (its other runs keep their metrics)."""
        runs = [run for part in parts for run in part["runs"]]
        reasons = [part["error"] for part in parts if "error" in part]
        reasons += [f"{r['robot']} / {r['controller']}: {r['failure']}" for r in runs if r.get("failed")]
        return {
            "key": point.key,
            "values": point.values,
            "status": "failed" if reasons else "done",
            "failure": reasons[0] if reasons else None,
            "runs": runs,
            "seconds": sum(part["seconds"] for part in parts),
        }

    def write(self, record: dict[str, Any]) -> Path:
        target = self.path(record["key"])
        write_atomic(target, json.dumps(record, indent=1))
        return target

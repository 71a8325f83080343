"""Read a run back from its MCAP file: its Trace, the resolved config and the run's labels.

The file is read as a stream (:class:`~mrrsim.record.mcap_stream.McapStream`), so that a file
whose run was killed reads up to its last complete chunk; :attr:`RecordedRun.torn` says so.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np
import orjson
from mcap.records import Channel, Message, Metadata

from mrrsim.record.channels import GROUPS, from_json, trace_from_channels
from mrrsim.record.mcap_stream import McapStream
from mrrsim.record.mcap_file import TOPICS
from mrrsim.sim import Trace


@dataclasses.dataclass
class RecordedRun:
    robot: str
    controller: str
    config: dict[str, Any]
    """The resolved experiment config the run was made with."""
    trace: Trace
    complete: bool
    """False if the run was interrupted before the file was finished."""
    metadata: dict[str, dict[str, str]]
    torn: str | None = None
    """None for a finished file; else why reading stopped early (a killed run's file, read up to
    its last complete chunk: see :attr:`until`)."""

    @property
    def until(self) -> float:
        """Time of the last tick read, s (NaN if none)."""
        return float(self.trace.t[-1]) if len(self.trace) else float("nan")


def _array(values: list) -> np.ndarray:
    return np.array(values, dtype=float)  # JSON null (NaN or ±inf when written) reads as NaN


def read_run(path: Path) -> RecordedRun:
    """The Trace and config recorded in ``path``, an MCAP written by :class:`~mrrsim.record.mcap_file.McapSink`
    (finished, or torn by a kill: then up to its last complete chunk)."""
    path = Path(path)
    stream = McapStream(path)
    metadata: dict[str, dict[str, str]] = {}
    topics = {topic: group for group, topic in TOPICS.items()}
    groups_of: dict[int, str] = {}
    rows: dict[str, list[dict[str, Any]]] = {group: [] for group in GROUPS}
    try:
        for record in stream:
            if isinstance(record, Message):
                group = groups_of.get(record.channel_id)
                if group is not None:
                    rows[group].append(orjson.loads(record.data))
            elif isinstance(record, Channel) and record.topic in topics:
                groups_of[record.id] = topics[record.topic]
            elif isinstance(record, Metadata):
                metadata[record.name] = dict(record.metadata)
    except (OSError, ValueError) as err:
        raise ValueError(f"{path}: not a readable mrrsim recording: {err}") from None
    if "run" not in metadata or "config" not in metadata:
        why = f" ({stream.torn})" if stream.torn else ""
        raise ValueError(f"{path}: no mrrsim run metadata (was it written by mrrsim?){why}")
    if not rows["joint_state"]:
        raise ValueError(f"{path}: holds no ticks" + (f" ({stream.torn})" if stream.torn else ""))
    n = min(len(r) for r in rows.values() if r)  # a torn last tick is dropped
    groups = {
        group: {key: _array([from_json(row[key]) for row in records[:n]]) for key in records[0]}
        for group, records in rows.items()
        if records
    }
    end = metadata.get("end", {})
    return RecordedRun(
        robot=metadata["run"]["robot"],
        controller=metadata["run"]["controller"],
        config=json.loads(metadata["config"]["json"]),
        trace=trace_from_channels(groups, end.get("failure")),
        complete=end.get("complete") == "true",
        metadata=metadata,
        torn=stream.torn,
    )

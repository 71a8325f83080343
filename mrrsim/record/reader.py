"""Read a run back from its MCAP file: its Trace, the resolved config and the run's labels."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np
import orjson
from mcap.exceptions import McapError
from mcap.reader import make_reader

from mrrsim.record.channels import GROUPS, from_json, trace_from_channels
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


def _array(values: list) -> np.ndarray:
    return np.array(values, dtype=float)  # JSON null (NaN or ±inf when written) reads as NaN


def read_run(path: Path) -> RecordedRun:
    """The Trace and config recorded in ``path``, an MCAP written by :class:`McapRecorder`."""
    path = Path(path)
    try:
        with path.open("rb") as stream:
            reader = make_reader(stream)
            metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
            topics = {topic: group for group, topic in TOPICS.items()}
            rows: dict[str, list[dict[str, Any]]] = {group: [] for group in GROUPS}
            for _, channel, message in reader.iter_messages(topics=list(topics)):
                rows[topics[channel.topic]].append(orjson.loads(message.data))
    except (OSError, McapError, ValueError) as err:
        raise ValueError(f"{path}: not a readable mrrsim recording: {err}") from None
    if "run" not in metadata or "config" not in metadata:
        raise ValueError(f"{path}: no mrrsim run metadata (was it written by mrrsim?)")
    if not rows["joint_state"]:
        raise ValueError(f"{path}: holds no ticks")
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
    )

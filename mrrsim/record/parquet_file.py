"""One run's trace as a Parquet table (``.parquet``), one row per control tick, one row group per block.

For pandas, polars or DuckDB rather than a viewer. Columns are the channel groups flattened, named
``<group>.<series>`` for a scalar per tick (``joint_state.t``), ``<group>.<series>.<joint>`` per
joint (``control.tau.joint1``) and ``<group>.<series>.<joint>.<k>`` per joint entry
(``controller.theta.joint2.4``, ``k`` from 0 as in the Rerun series), ``<joint>`` the joint's label
(a module robot's ``joint1``, ``joint2``; a file robot's joint name, ``control.tau.shoulder``: the
names a CSV log for ``mrrsim identify`` uses); float64, SI units
(:mod:`mrrsim.record.channels`). The link poses are not written: they follow from ``q``. The file's
key-value metadata holds the run's records (``run``, ``config``, ``versions``) and, on close,
``end``, each as JSON.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from mrrsim.record.channels import Groups
from mrrsim.record.sinks import Block, RunEnd, RunHeader, register_sink

TIME = "joint_state.t"


def columns(groups: Groups, joints: tuple[str, ...] = ()) -> dict[str, np.ndarray]:
    """Column name -> values (T,) of one block's groups, per joint by its label in ``joints``
    (``joint<j>`` from 1 where none is given)."""
    out = {}
    for group, fields in groups.items():
        for name, values in fields.items():
            if values.ndim == 1:
                out[f"{group}.{name}"] = values
                continue
            for j in range(values.shape[1]):
                label = joints[j] if joints else f"joint{j + 1}"
                if values.ndim == 2:
                    out[f"{group}.{name}.{label}"] = values[:, j]
                else:
                    for k in range(values.shape[2]):
                        out[f"{group}.{name}.{label}.{k}"] = values[:, j, k]
    return out


class ParquetSink:
    """Writes one run's blocks into ``path`` (which must not exist), one row group each."""

    def __init__(self, path: Path, header: RunHeader) -> None:
        self.path = Path(path)
        if self.path.exists():
            raise FileExistsError(f"{self.path} exists")
        self.metadata = {name: json.dumps(record, ensure_ascii=False) for name, record in header.metadata.items()}
        self.joints = header.joints
        self.writer: pq.ParquetWriter | None = None  # opened on the first block, which fixes the columns
        self.closed = False

    def _open(self, schema: pa.Schema) -> pq.ParquetWriter:
        return pq.ParquetWriter(self.path, schema.with_metadata(self.metadata), compression="zstd")

    def write(self, block: Block) -> None:
        table = pa.table(columns(block.groups, self.joints))
        if self.writer is None:
            self.writer = self._open(table.schema)
        self.writer.write_table(table)

    def close(self, end: RunEnd) -> None:
        """Add the ``end`` record and finish the file (an empty table if no block came); idempotent."""
        if self.closed:
            return
        self.closed = True
        if self.writer is None:
            self.writer = self._open(pa.schema([(TIME, pa.float64())]))
        record = {"complete": end.complete, "ticks": end.ticks, "failure": end.failure}
        self.writer.add_key_value_metadata({"end": json.dumps(record)})
        self.writer.close()


def read_times(path: Path) -> np.ndarray:
    """The ticks' times, s, by pyarrow's Parquet reader."""
    return pq.read_table(path, columns=[TIME]).column(TIME).to_numpy()


#: Bytes per tick and joint of the paper suite's most verbose run (IT2 varying: 4.55 MB for 6001
#: ticks of 2 joints), rounded up.
BYTES_PER_TICK = 390

register_sink("parquet", ".parquet", ParquetSink, read_times, BYTES_PER_TICK)

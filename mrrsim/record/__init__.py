"""Recording: run directories, results.json and tables, the recording sinks, figures.

Importing it registers mrrsim's own sinks (``mcap``, ``rerun``, ``parquet``; :mod:`mrrsim.record.sinks`).
"""

from mrrsim.record import mcap_file, parquet_file, rerun_file  # noqa: F401 - each registers its sink
from mrrsim.record.results import new_run_dir, provenance, slug
from mrrsim.record.sinks import SINKS, Block, RunEnd, RunHeader, Sink, register_sink, sink_type

__all__ = [
    "SINKS",
    "Block",
    "RunEnd",
    "RunHeader",
    "Sink",
    "new_run_dir",
    "provenance",
    "register_sink",
    "sink_type",
    "slug",
]

"""``mrrsim recover``: finish a killed run's recordings so that every tool opens them.

A run killed mid-write (``kill -9``, an OOM kill, a power cut) leaves each MCAP without its
summary and index, and each Rerun file without its footer. :func:`recover_mcap` rewrites an MCAP,
as ``mcap recover`` does, from its records up to the last complete chunk (the torn chunk cannot be
decoded), with a summary, chunk and message indexes and statistics; :func:`recover_rrd` has Rerun's
own ``rerun rrd merge`` rewrite a ``.rrd`` with its footer. A finished file is left alone; a
rewritten one replaces the original atomically (:mod:`mrrsim.record.files`).
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import warnings
from pathlib import Path

from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Header, Message, Metadata, Schema
from mcap.writer import CompressionType, Writer

from mrrsim.progress import progress_bar
from mrrsim.record.files import replacing
from mrrsim.record.mcap_stream import McapStream


@dataclasses.dataclass(frozen=True)
class Recovery:
    """What :func:`recover_run` did to one file: ``action`` is "intact" or what was rewritten."""

    path: Path
    action: str
    rewritten: bool


def mcap_intact(path: Path) -> bool:
    """Whether the MCAP at ``path`` has its summary (a finished file)."""
    try:
        with Path(path).open("rb") as stream:
            return make_reader(stream).get_summary() is not None
    except (McapError, ValueError, EOFError, OSError):
        return False


def recover_mcap(path: Path) -> str:
    """Rewrite the MCAP at ``path`` from every record up to its last complete chunk, with a
    summary and indexes; what was kept."""
    path = Path(path)
    stream = McapStream(path)
    schemas: dict[int, int] = {}
    channels: dict[int, int] = {}
    messages, last = 0, None
    with replacing(path) as temporary, temporary.open("wb") as out:
        writer: Writer | None = None
        for record in stream:
            if isinstance(record, Header):
                writer = Writer(out, compression=CompressionType.ZSTD)
                writer.start(profile=record.profile, library=record.library)
            elif writer is None:
                continue
            elif isinstance(record, Schema) and record.id not in schemas:
                schemas[record.id] = writer.register_schema(record.name, record.encoding, record.data)
            elif isinstance(record, Channel) and record.id not in channels:
                schema = schemas.get(record.schema_id, 0)
                channels[record.id] = writer.register_channel(
                    record.topic, record.message_encoding, schema, record.metadata
                )
            elif isinstance(record, Message):
                writer.add_message(
                    channels[record.channel_id], record.log_time, record.data, record.publish_time, record.sequence
                )
                messages, last = messages + 1, record.log_time
            elif isinstance(record, Metadata):
                writer.add_metadata(record.name, record.metadata)
            elif isinstance(record, Attachment):
                writer.add_attachment(record.log_time, record.create_time, record.name, record.media_type, record.data)
        if writer is None:
            raise ValueError(f"{path}: not an MCAP file ({stream.torn})")
        writer.add_metadata("recovered", {"by": "mrrsim recover", "torn": stream.torn or "", "messages": str(messages)})
        writer.finish()
    until = "" if last is None else f", up to log time {last / 1e9:.2f} s"
    return f"rewrote with summary and index: {messages} messages{until} ({stream.torn})"


def rrd_intact(path: Path) -> bool:
    """Whether the Rerun file at ``path`` has its footer (a finished file)."""
    import rerun.chunk

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Rerun warns of a footer-less "legacy" file: that is the question
        try:
            rerun.chunk.RrdReader(path).store()
        except (RuntimeError, ValueError, OSError):
            return False
    return True


def recover_rrd(path: Path) -> str:
    """Rewrite the Rerun file at ``path`` with its footer, by ``rerun rrd merge`` (every complete
    message, the recording and its blueprint); what was done."""
    path = Path(path)
    with replacing(path, suffix=".tmp.rrd") as temporary:  # rerun rrd merge writes by the suffix
        command = [
            sys.executable,
            "-m",
            "rerun",
            "rrd",
            "merge",
            "--continue-on-error",
            str(path),
            "-o",
            str(temporary),
        ]
        done = subprocess.run(command, capture_output=True, text=True, check=False)
        if done.returncode != 0 or not rrd_intact(temporary):
            why = done.stderr.strip()[-500:] or f"exit {done.returncode}, no output"
            raise ValueError(f"{path}: rerun rrd merge could not finish it ({why})")
    return "rewrote with its footer (rerun rrd merge)"


#: File suffix -> (is it finished?, finish it).
RECOVERABLE = {".mcap": (mcap_intact, recover_mcap), ".rrd": (rrd_intact, recover_rrd)}


def recover_run(directory: Path, progress: bool = False) -> list[Recovery]:
    """Every MCAP and Rerun file of a run directory, finished where it was not (``progress``: a
    bar); a file with nothing readable in it is left as it is, and says so."""
    paths = sorted(p for p in Path(directory).iterdir() if p.suffix in RECOVERABLE and not p.name.startswith("."))
    out = []
    for path in progress_bar(iterable=paths, unit="file", desc="recover", disable=not progress):
        intact, recover = RECOVERABLE[path.suffix]
        if intact(path):
            out.append(Recovery(path, "intact", False))
            continue
        try:
            out.append(Recovery(path, recover(path), True))
        except ValueError as err:  # e.g. a file created on a full disk, empty: nothing to keep
            out.append(Recovery(path, f"left as it is, nothing to recover: {err}", False))
    return out

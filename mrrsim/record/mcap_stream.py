"""An MCAP file read in file order, record by record, up to its last complete record.

A file whose writer was killed (``kill -9``, an OOM kill, a power cut) has no summary and no
footer, and its last chunk is torn: the indexed reader fails on it. Read as a stream, every chunk
written before the kill is whole and decodes. :class:`McapStream` yields those records and stops
at the torn tail, saying where and why; mrrsim's reader and ``mrrsim recover`` both read this way.
"""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Iterator

from mcap.exceptions import McapError
from mcap.records import DataEnd, Footer, McapRecord
from mcap.stream_reader import StreamReader


class McapStream:
    """The records of the MCAP at ``path`` (chunks decoded), in file order.

    After iterating, :attr:`intact` says whether the file ended with its footer (a finished file),
    and :attr:`torn` why reading stopped early (None for a finished file). A file that does not
    start as an MCAP raises ValueError."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.intact = False
        self.torn: str | None = None

    def __iter__(self) -> Iterator[McapRecord]:
        with self.path.open("rb") as stream:
            reader = StreamReader(stream, validate_crcs=True).records
            ended, started = False, False
            while True:
                try:
                    record = next(reader)
                except StopIteration:
                    break
                except (McapError, ValueError, EOFError, struct.error) as err:  # struct: cut inside a record
                    detail = str(err) or type(err).__name__
                    if not started:
                        raise ValueError(f"{self.path}: not an MCAP file ({detail})") from None
                    self.torn = f"torn at byte {stream.tell()} of {self.path.stat().st_size}: {detail}"
                    return
                started = True
                ended = ended or isinstance(record, DataEnd)
                if isinstance(record, Footer):
                    self.intact = ended
                yield record
            if not self.intact:
                self.torn = "ends without its footer"

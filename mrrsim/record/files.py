"""Writing files so that a crash never leaves one torn: a temporary file beside the target,
flushed to disk, then renamed over it (atomic on POSIX), so that a reader sees the old file or
the new one."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Iterator


@contextlib.contextmanager
def replacing(target: Path, suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path beside ``target`` to write (hidden, ending in ``suffix``, so that no
    glob for the target's kind finds it); when the block ends without error it is synced and
    renamed over ``target``, else removed. The file keeps ``target``'s mode (a new one gets the
    umask's)."""
    target = Path(target)
    handle, name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=suffix)
    os.close(handle)
    temporary = Path(name)
    os.chmod(temporary, target.stat().st_mode & 0o7777 if target.exists() else 0o666 & ~_umask())
    try:
        yield temporary
        with temporary.open("rb+") as f:
            os.fsync(f.fileno())
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(target: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``target`` through :func:`replacing`."""
    with replacing(target) as temporary:
        temporary.write_text(text, encoding="utf-8")


class OutputError(OSError):
    """A directory cannot take what a job would write: raised before anything runs.
    ``no_room`` is True if it can be written but lacks the space, False if it cannot be written."""

    def __init__(self, message: str, no_room: bool) -> None:
        super().__init__(message)
        self.no_room = no_room


MiB = 2**20


def check_output(root: Path, needed: int = 0, what: str = "") -> None:
    """Before a job writes under ``root``: that it can be created and written (a probe file is
    written, synced and removed), and that its file system has ``needed`` bytes free (``what``
    says what they are for). :class:`OutputError` with the reason otherwise."""
    root = Path(root)
    try:
        root.mkdir(parents=True, exist_ok=True)
        handle, probe = tempfile.mkstemp(dir=root, prefix=".mrrsim-probe-")
        try:
            os.write(handle, b"probe\n")
            os.fsync(handle)
        finally:
            os.close(handle)
            os.unlink(probe)
    except OSError as err:
        raise OutputError(f"cannot write to {root}: {err.strerror or err}", no_room=False) from None
    free = shutil.disk_usage(root).free
    if free < needed:
        raise OutputError(
            f"{root} has {free / MiB:.1f} MiB free, and this job writes about {needed / MiB:.1f} MiB"
            + (f" ({what})" if what else ""),
            no_room=True,
        )

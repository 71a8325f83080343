"""A local static server that answers HTTP Range requests, for the Lichtblick browser test.

Lichtblick's remote-file source reads an MCAP by byte ranges and refuses a server without them
("Support for HTTP Range requests was not detected"), and ``python -m http.server`` answers every
request with the whole file. This one serves folders under URL prefixes on 127.0.0.1, on a free
port, each file with ``Accept-Ranges: bytes``, and a ``Range: bytes=a-b`` (or ``a-``, or ``-n``)
with ``206 Partial Content``; a range past the end gets ``416``.
"""

from __future__ import annotations

import http.server
import re
import shutil
import threading
from functools import partial
from pathlib import Path
from typing import BinaryIO

_RANGE = re.compile(r"bytes=(\d*)-(\d*)$")


class _Handler(http.server.SimpleHTTPRequestHandler):
    def __init__(self, *args, roots: dict[str, Path], **kwargs) -> None:
        self.roots = roots
        super().__init__(*args, **kwargs)

    def translate_path(self, path: str) -> str:
        path = path.split("?", 1)[0].split("#", 1)[0]
        for prefix, root in self.roots.items():  # longest prefix first
            if path.startswith(prefix):
                return str(root / (path[len(prefix) :] or "index.html"))
        return ""

    def log_message(self, format: str, *args) -> None:
        pass

    def send_head(self) -> BinaryIO | None:
        path = Path(self.translate_path(self.path))
        if not path.is_file():
            self.send_error(404)
            return None
        size = path.stat().st_size
        start, end = 0, size - 1
        wanted = _RANGE.match(self.headers.get("Range", ""))
        if wanted:
            first, last = wanted.groups()
            if first:
                start, end = int(first), min(int(last), size - 1) if last else size - 1
            elif last:
                start = max(size - int(last), 0)
            if start > end:
                self.send_response(416)
                self.send_header("Content-Range", f"bytes */{size}")
                self.end_headers()
                return None
            self.send_response(206)
            self.send_header("Content-Range", f"bytes {start}-{end}/{size}")
        else:
            self.send_response(200)
        self.send_header("Content-Type", self.guess_type(str(path)))
        self.send_header("Content-Length", str(end - start + 1))
        self.send_header("Accept-Ranges", "bytes")
        self.end_headers()
        stream = path.open("rb")
        stream.seek(start)
        self._remaining = end - start + 1
        return stream

    def copyfile(self, source: BinaryIO, outputfile: BinaryIO) -> None:
        shutil.copyfileobj(_Limited(source, self._remaining), outputfile)


class _Limited:
    """The first ``n`` bytes of a stream, for ``shutil.copyfileobj``."""

    def __init__(self, stream: BinaryIO, n: int) -> None:
        self.stream, self.n = stream, n

    def read(self, size: int = -1) -> bytes:
        size = self.n if size < 0 else min(size, self.n)
        data = self.stream.read(size)
        self.n -= len(data)
        return data


class RangeServer:
    """``with RangeServer({"/run/": run_dir, "/": web_dir}) as server:`` serves both on
    ``server.origin`` (``http://127.0.0.1:<port>``) until the block ends."""

    def __init__(self, roots: dict[str, Path]) -> None:
        ordered = dict(sorted(((p, Path(r)) for p, r in roots.items()), key=lambda item: -len(item[0])))
        self.httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), partial(_Handler, roots=ordered))
        self.origin = f"http://127.0.0.1:{self.httpd.server_address[1]}"

    def __enter__(self) -> RangeServer:
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()
        return self

    def __exit__(self, *exc) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()


def main(argv: list[str]) -> None:
    """``python tests/system/range_server.py RUN_DIR LICHTBLICK_WEB``: serve both and print, per
    MCAP of the run, the Lichtblick URL that opens it with the run's layout; Ctrl-C stops."""
    if len(argv) != 2 or not Path(argv[0]).is_dir() or not (Path(argv[1]) / "index.html").is_file():
        raise SystemExit("usage: range_server.py RUN_DIR LICHTBLICK_WEB (the folder holding index.html)")
    run = Path(argv[0])
    with RangeServer({"/run/": run, "/": Path(argv[1])}) as server:
        for recording in sorted(run.glob("*.mcap")):
            print(
                f"{server.origin}/?ds=remote-file&ds.url={server.origin}/run/{recording.name}"
                f"&layoutUrl={server.origin}/run/foxglove_layout.json",
                flush=True,
            )
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            pass


if __name__ == "__main__":
    import sys

    main(sys.argv[1:])

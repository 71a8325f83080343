"""The commands that read a run directory: ``view``, ``plot``, ``recover`` and ``compare``."""

from __future__ import annotations

import sys
from pathlib import Path

from mrrsim.cli.base import Command, error, positive_int
from mrrsim.cli.errors import REPAIR, RESULTS

RUN_DIR = "a run directory written by mrrsim run"


def recordings(command: str, run_dir: str, suffix: str) -> list[Path] | None:
    """The run directory's recordings of one format, or None after saying why there are none."""
    directory = Path(run_dir)
    if not directory.is_dir():
        error(command, f"{directory} is not a directory")
        return None
    paths = sorted(p for p in directory.glob(f"*{suffix}") if not p.name.startswith("."))
    if not paths:
        error(command, f"{directory} holds no {suffix} recordings (was it run with --no-record?)")
        return None
    return paths


def _free_port() -> int:
    import socket

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def web_viewer(paths: list[Path], port: int | None = None) -> tuple[list[str], str]:
    """The command that serves Rerun's offline web viewer on loopback with ``paths`` loaded (its
    gRPC proxy on a free port, the page on ``port`` or a free one), and the URL to open.

    Parameters
    ----------
    paths
        The ``.rrd`` files to load.
    port
        The page's port (default: a free one).
    """
    import urllib.parse

    web, grpc = port or _free_port(), _free_port()
    command = [sys.executable, "-m", "rerun", "--serve-web", "--bind", "127.0.0.1"]
    command += ["--web-viewer-port", str(web), "--port", str(grpc), *map(str, paths)]
    source = urllib.parse.quote(f"rerun+http://127.0.0.1:{grpc}/proxy", safe="")
    return command, f"http://127.0.0.1:{web}/?url={source}"


def _note_torn(paths: list[Path], run_dir: str) -> None:
    """Say which Rerun files lack their footer (a killed run's), and how to finish them."""
    from mrrsim.record.recover import rrd_intact

    torn = [p.name for p in paths if not rrd_intact(p)]
    if torn:
        print(
            f"note: {len(torn)} recording(s) lack their footer (a killed run?): {', '.join(torn)}; the viewer "
            f"reads them up to their last complete message, `mrrsim recover {run_dir}` finishes them",
            file=sys.stderr,
        )


def _serve(command: list[str], url: str, count: int) -> int:
    """Serve the web viewer until Ctrl-C or SIGTERM, then stop it with its whole session."""
    import contextlib
    import os
    import signal
    import subprocess

    # Its own session, so that stopping it stops the viewer binary that `python -m rerun` starts
    # too; Rerun's log lines go to stderr.
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, start_new_session=True)
    print(f"Rerun's web viewer, with {count} recording(s): {url}\n(Ctrl-C stops it)", flush=True)
    # SIGTERM (kill, a job's end) stops it as Ctrl-C does: otherwise this process would die without
    # stopping the viewer, which keeps serving, and using CPU, in its own session.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        return process.wait()
    except KeyboardInterrupt:
        return 0
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGTERM)
        process.wait()


class View(Command):
    """Open the Rerun viewer on every .rrd of a run directory, or (--compare) on the controllers
    overlaid, natively or (--web) in a browser."""

    name = "view"
    help = "open the Rerun viewer on a run's recordings"

    def add_arguments(self, parser):
        parser.add_argument("run_dir", help=RUN_DIR)
        parser.add_argument("--dry-run", action="store_true", help="print the viewer command instead of running it")
        parser.add_argument(
            "--web",
            action="store_true",
            help="serve Rerun's offline web viewer on 127.0.0.1 and print its URL (for a machine without a display)",
        )
        parser.add_argument("--port", type=positive_int, help="the web viewer's port (default: a free one)")
        parser.add_argument(
            "--compare",
            action="store_true",
            help="write RUN_DIR/compare.rrd from the MCAP files (every controller's error and torque per joint in "
            "shared plots) and open it instead of the runs' own recordings",
        )

    def _paths(self, args) -> list[Path] | None:
        from mrrsim.record.compare import COMPARE, write_comparison

        if args.compare:
            sources = recordings(self.name, args.run_dir, ".mcap")
            if sources is None:
                return None
            paths = [write_comparison(sources, Path(args.run_dir) / COMPARE)]
            print(f"wrote {paths[0]} from {len(sources)} recordings", flush=True)
            return paths
        paths = recordings(self.name, args.run_dir, ".rrd")
        if paths is None:
            return None
        paths = [p for p in paths if p.name != COMPARE] or paths
        _note_torn(paths, args.run_dir)
        return paths

    def run(self, args):
        import os
        import subprocess

        paths = self._paths(args)
        if paths is None:
            return 2
        if args.web:
            command, url = web_viewer(paths, args.port)
        else:
            command, url = [sys.executable, "-m", "rerun", *map(str, paths)], None
            headless = sys.platform.startswith("linux") and not (
                os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
            )
            if headless and not args.dry_run:
                error(
                    self.name,
                    "no display here (DISPLAY and WAYLAND_DISPLAY are unset, as over SSH); "
                    "use mrrsim view --web, which serves the viewer to a browser",
                )
                return 2
        if args.dry_run:
            print(" ".join(command) + (f"\n{url}" if url else ""))
            return 0
        if url is None:
            return subprocess.run(command, check=False).returncode
        return _serve(command, url, len(paths))


class Plot(Command):
    """Re-draw a run's figures from its MCAP recordings alone."""

    name = "plot"
    help = "re-draw a run's figures from its MCAP recordings alone"

    def add_arguments(self, parser):
        parser.add_argument("run_dir", help=RUN_DIR)
        parser.add_argument("--out", help="directory for the PNGs (default: the run directory)")

    def run(self, args):
        from mrrsim.experiment.report import redraw_figures

        paths = recordings(self.name, args.run_dir, ".mcap")
        if paths is None:
            return 2
        out = Path(args.out) if args.out else Path(args.run_dir)
        figures, runs, partial, torn = redraw_figures(paths, out)
        if partial:
            print(f"note: incomplete recordings (interrupted runs): {', '.join(partial)}", file=sys.stderr)
        for note in torn:
            print(f"note: {note}", file=sys.stderr)
        if torn:
            print(f"note: `mrrsim recover {args.run_dir}` rewrites them with their summary and index", file=sys.stderr)
        print(f"re-drew {len(figures)} figures from {runs} recordings into {out}")
        return 0


class Recover(Command):
    """Finish a killed run's recordings: MCAP files get their summary and index, Rerun files their footer."""

    name = "recover"
    help = "finish a killed run's recordings (MCAP summary and index, Rerun footer), in place"
    failures = REPAIR

    def add_arguments(self, parser):
        parser.add_argument("run_dir", help=RUN_DIR)
        parser.add_argument("--quiet", action="store_true", help="no progress bar")

    def run(self, args):
        from mrrsim.record.recover import recover_run

        directory = Path(args.run_dir)
        if not directory.is_dir():
            error(self.name, f"{directory} is not a directory")
            return 2
        done = recover_run(directory, progress=not args.quiet)
        if not done:
            error(self.name, f"{directory} holds no .mcap or .rrd recordings")
            return 2
        for r in done:
            print(f"{r.path.name}: {r.action}")
        rewritten, intact = sum(r.rewritten for r in done), sum(r.action == "intact" for r in done)
        left = len(done) - rewritten - intact
        print(
            f"\n{rewritten} of {len(done)} recordings rewritten, {intact} were intact"
            + (f", {left} had nothing to recover" if left else "")
        )
        return 0


class Compare(Command):
    """Print two runs' tables side by side with the differences."""

    name = "compare"
    help = "print two runs' tables side by side, with the differences"
    failures = RESULTS

    def add_arguments(self, parser):
        parser.add_argument("run_a", help=RUN_DIR)
        parser.add_argument("run_b", help="another run directory")

    def run(self, args):
        from mrrsim.analysis.compare import compare_table, load_results

        a, b = load_results(args.run_a), load_results(args.run_b)
        print(compare_table(a, b, Path(args.run_a).name, Path(args.run_b).name))
        return 0

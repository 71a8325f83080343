"""``mrrsim ARGS`` in this process, as the console script runs it: what the tests' ``mrrsim_cli``
fixture and the docs' shown commands use instead of a subprocess, which pays 2.5 s of imports a call."""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
from pathlib import Path


def in_process(args, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """``mrrsim ARGS`` through the console script's own entry point (``mrrsim.cli:main``, the
    installed package's, as the script imports it) in this process, in ``cwd`` if given: its stdout
    and stderr captured, its exit code from what it returns or the SystemExit it raises (argparse's).
    What a call registers (a plugin's controller types, the plugins loaded) is taken back
    afterwards, so that each call sees the registries as a fresh process would."""
    from mrrsim import plugins as plugin_loader
    from mrrsim.cli import main
    from mrrsim.registry import PLUGINS, REGISTRIES

    entries = {what: dict(registry._entries) for what, registry in REGISTRIES.items()}
    plugins, modules, entry_points = list(PLUGINS), set(sys.modules), plugin_loader._entry_points_loaded
    out, err, here = io.StringIO(), io.StringIO(), os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(args))
            except SystemExit as stop:
                code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
                if isinstance(stop.code, str):
                    print(stop.code, file=sys.stderr)
    finally:
        os.chdir(here)
        for what, registry in REGISTRIES.items():
            if what in entries:
                registry._entries.clear()
                registry._entries.update(entries[what])
        added = [p for p in PLUGINS if p not in plugins]
        PLUGINS[:] = plugins
        for name in added:  # a plugin file is imported under its stem; a module under its name
            stem = Path(name).stem if name.endswith(".py") or "/" in name else name
            if stem not in modules:
                sys.modules.pop(stem, None)
        plugin_loader._entry_points_loaded = entry_points
    return subprocess.CompletedProcess(["mrrsim", *args], code, out.getvalue(), err.getvalue())

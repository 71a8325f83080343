import os

from hypothesis import HealthCheck, settings

# CI must be deterministic (a red CI lands nothing), so the default profile draws the same
# examples every run; "thorough" (HYPOTHESIS_PROFILE=thorough) explores afresh, ten times as many.
settings.register_profile(
    "default", max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("thorough", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


import subprocess  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402
from cli_runner import in_process  # noqa: E402
from required_tools import in_ci  # noqa: E402


@pytest.fixture
def mrrsim_cli():
    """Run ``mrrsim ARGS`` as a user would, through the console script's entry point: in this
    process (a subprocess pays 2.5 s of imports a call; ``cli_runner.in_process``), or, with
    ``process=True``, the installed console script itself in a subprocess (not ``python -m``,
    which would import the checkout's sources instead of the installed package), for what only a
    fresh process shows (an environment, a signal, the interpreter's exit)."""
    script = Path(sys.executable).with_name("mrrsim")

    def run(*args: str, process: bool = False) -> subprocess.CompletedProcess:
        if not process:
            return in_process(args)
        return subprocess.run([str(script), *args], capture_output=True, text=True, check=False)

    return run


@pytest.fixture
def tmpfs(tmp_path):
    """Mount a real tmpfs: ``tmpfs("6m")``, or ``tmpfs("1m", "ro")`` read-only. Where mounting is
    not permitted (not root, a container without the capability) the test is skipped with the
    reason, except in CI (``CI`` true), which runs as root and fails instead."""
    mounted: list[Path] = []

    def mount(size: str, *options: str) -> Path:
        where = tmp_path / f"tmpfs{len(mounted)}"
        where.mkdir()
        command = ["mount", "-t", "tmpfs", "-o", ",".join([f"size={size}", *options]), "tmpfs", str(where)]
        try:
            done = subprocess.run(command, capture_output=True, text=True, check=False)
            reason = done.stderr.strip() if done.returncode else None
        except OSError as err:
            reason = str(err)
        if reason is not None:
            if in_ci():
                pytest.fail(f"CI runs as root and must be able to mount a tmpfs: {reason}")
            pytest.skip(f"mounting a tmpfs is not permitted here: {reason}")
        mounted.append(where)
        return where

    yield mount
    for where in reversed(mounted):
        subprocess.run(["umount", "-l", str(where)], capture_output=True, check=False)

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


@pytest.fixture
def mrrsim_cli():
    """Run the installed ``mrrsim`` console script, as a user would (not ``python -m``, which
    would import the checkout's sources instead of the installed package)."""
    script = Path(sys.executable).with_name("mrrsim")

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([str(script), *args], capture_output=True, text=True, check=False)

    return run

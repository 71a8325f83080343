"""The first run says what it does: on a cold numba cache one line before the first tick says the
kernels compile and about how long; the tick bar's clock starts after the first tick, so the
compilation gives no estimate of hours; off a terminal the bar refreshes at most every 10 s."""

from __future__ import annotations

import io
import os
import subprocess
import sys
import time

from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.progress import OFF_TERMINAL_INTERVAL, TickCounter, progress_bar
from mrrsim.resources import configs_dir
from mrrsim.sim.compiled import COLD_MESSAGE

_CHECK = "from mrrsim.sim.compiled import cold_cache; print(cold_cache())"


def _cold(**env: str) -> str:
    """cold_cache() in a fresh interpreter with ``env`` added (numba reads its cache folder at import)."""
    done = subprocess.run([sys.executable, "-P", "-c", _CHECK], env={**os.environ, **env}, capture_output=True, text=True, check=True)
    return done.stdout.strip()


def test_an_empty_numba_cache_is_cold_and_a_used_one_warm(tmp_path):
    assert _cold(NUMBA_CACHE_DIR=str(tmp_path / "empty")) == "True"
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["sim.duration=0.05", "robots=[parallel]"])
    run_suite(config, progress=False)  # compiles into (or loads from) this process's cache
    assert _cold() == "False"  # the same cache, as the next run finds it


def test_a_cold_cache_is_said_before_the_first_tick(monkeypatch, capsys):
    import mrrsim.experiment.suite as suite

    monkeypatch.setattr(suite, "cold_cache", lambda: True)
    config = load_experiment(configs_dir() / "paper_handtuned.yaml", ["sim.duration=0.05", "robots=[parallel]"])
    run_suite(config, progress=True)
    err = capsys.readouterr().err
    assert err.startswith(COLD_MESSAGE + "\n") and "tick" in err[len(COLD_MESSAGE) :]


def test_the_tick_clock_starts_after_the_first_tick():
    bar = progress_bar(total=1000, file=io.StringIO(), unit="tick")
    count = TickCounter(bar)
    time.sleep(0.5)  # a first tick that compiles
    count()
    assert bar.n == 1 and bar.format_dict["elapsed"] < 0.1
    for _ in range(99):
        count()
    rate = bar.format_dict["rate"] or bar.n / max(bar.format_dict["elapsed"], 1e-9)
    assert bar.n == 100 and (bar.total - bar.n) / rate < 5.0  # the estimate is of ticks, not of the compile
    bar.close()


def test_off_a_terminal_the_bar_refreshes_at_most_every_10_s(monkeypatch):
    monkeypatch.setattr(sys, "stderr", io.StringIO())  # not a terminal, as a log file or CI
    bar = progress_bar(total=10, file=io.StringIO())
    assert bar.mininterval == OFF_TERMINAL_INTERVAL == 10.0
    bar.close()

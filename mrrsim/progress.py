"""Progress bars as a user reads them: on a terminal, tqdm's bar; off one (a log file, CI, a
pipe), at most one line per 10 s, since each refresh there is a line of its own. A tick bar's clock
starts at the first tick, so that the kernels' compilation on a cold cache (about 20 s, once:
:func:`mrrsim.sim.compiled.cold_cache`) gives no estimate of hours."""

from __future__ import annotations

import sys
from typing import Any

from tqdm import tqdm

#: Seconds between refreshes when the bar does not write to a terminal.
OFF_TERMINAL_INTERVAL = 10.0


def progress_bar(**options: Any) -> tqdm:
    """A tqdm bar on stderr with ``options``, refreshed at most every
    :data:`OFF_TERMINAL_INTERVAL` s when stderr is not a terminal."""
    if not sys.stderr.isatty():
        options.setdefault("mininterval", OFF_TERMINAL_INTERVAL)
        options.setdefault("maxinterval", OFF_TERMINAL_INTERVAL * 6)
    return tqdm(**options)


class TickCounter:
    """A bar's per-tick callback whose clock, rate and estimate restart after the first tick
    (which holds any compilation)."""

    def __init__(self, bar: tqdm) -> None:
        self.bar, self.started = bar, False

    def __call__(self) -> None:
        if not self.started:
            self.started = True
            done = self.bar.n + 1
            self.bar.reset(total=self.bar.total)  # time and rate from now on; no ETA of the compilation
            self.bar.update(done)
            return
        self.bar.update()

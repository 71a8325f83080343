"""User control laws for the tests, loaded by import path as a user's would be."""

import numpy as np

from mrrsim.control import ControlLaw


class Scaled(ControlLaw):
    """τ = gain·(e + 0.1ė): a user's proportional-derivative law."""

    def __init__(self, gain: float) -> None:
        self.gain = gain

    def __call__(self, e, e_dot, dt):
        u = self.gain * (e + 0.1 * e_dot)
        return u, {"u_user": u}


class Unstable(ControlLaw):
    """Positive feedback: the run must diverge and be reported as failed."""

    def __call__(self, e, e_dot, dt):
        return -400.0 * e, {}


class FailsAfter(ControlLaw):
    """A PD law that raises RuntimeError on call ``calls + 1``: a run stopped by an error mid-run."""

    def __init__(self, calls: int) -> None:
        self.calls, self.made = calls, 0

    def reset(self, batch: int, n_joints: int) -> None:
        self.made = 0

    def __call__(self, e, e_dot, dt):
        self.made += 1
        if self.made > self.calls:
            raise RuntimeError(f"law failed on call {self.made}")
        u = 150.0 * e + 15.0 * e_dot
        return u, {"u_pd": u}


__all__ = ["FailsAfter", "Scaled", "Unstable", "np"]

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


__all__ = ["Scaled", "Unstable", "np"]

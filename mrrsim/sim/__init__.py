"""Simulation: the fixed-rate loop around MuJoCo in its parts, the encoder, and the Trace it returns."""

from mrrsim.sim.loop import Run, simulate
from mrrsim.sim.sensors import Encoder
from mrrsim.sim.trace import Trace

__all__ = ["Encoder", "Run", "Trace", "simulate"]

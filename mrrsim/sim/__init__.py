"""Simulation: the fixed-rate loop around MuJoCo, sensors, disturbances, and the Trace it returns."""

from mrrsim.sim.disturbances import Disturbance, PayloadChange
from mrrsim.sim.loop import Run, simulate
from mrrsim.sim.sensors import Encoder
from mrrsim.sim.trace import Trace

__all__ = ["Disturbance", "Encoder", "PayloadChange", "Run", "Trace", "simulate"]

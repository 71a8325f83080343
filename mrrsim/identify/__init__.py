"""Identification: a robot's plant parameters fitted to logged joint data with ``mujoco.sysid``.

Logs are read from CSV, Parquet, mrrsim's MCAP or ROS 2 bags (:func:`read_log`), the plant is the
robot's MuJoCo model with its parameters exposed (:func:`plant_model`), and :func:`fit` fits them
with confidence intervals; :func:`identify` is ``mrrsim identify CONFIG``.
"""

from mrrsim.identify.fit import Estimate, FitResult, fit
from mrrsim.identify.logs import JointLog, LogError, read_log
from mrrsim.identify.plant import PlantModel, plant_model
from mrrsim.identify.run import IdentifyOutcome, identify

__all__ = [
    "Estimate",
    "FitResult",
    "IdentifyOutcome",
    "JointLog",
    "LogError",
    "PlantModel",
    "fit",
    "identify",
    "plant_model",
    "read_log",
]

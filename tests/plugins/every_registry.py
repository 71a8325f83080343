"""A plugin that adds one entry to every other registry, each through the registry's own call: an
inference engine (TSK5's kernel at m = n = 0.5), a recording sink (the ticks' times as text), a
robot module (a ballast: the payload's MJCF under another name), a stability case, a rate
estimator (the two-tick difference (q_k − q_{k−2})/2T) and a tuning sampler (Optuna's random
sampler under another name)."""

import dataclasses
from pathlib import Path
from typing import Literal

import numpy as np

from mrrsim.config import Pluggable
from mrrsim.control.rate import RateFilter, register_rate_estimator
from mrrsim.control.schema import Strict
from mrrsim.fuzzy import closed_form
from mrrsim.fuzzy.engines import ENGINES, TSK5, Engine
from mrrsim.record.sinks import register_sink
from mrrsim.resources import models_dir
from mrrsim.robot import MODULES
from mrrsim.robot.modules.payload import PAYLOAD, PayloadParams
from mrrsim.stability.cases import CASES
from mrrsim.tune.samplers import SamplerKind, register_sampler

half = {"m": 0.5, "n": 0.5}
ENGINES.register(
    "tsk5_half",
    Engine(
        "tsk5_half",
        lambda f_lower, f_upper, y_left, y_right: closed_form.tsk5(f_lower, f_upper, y_left, **half),
        (),
        False,
        "(3.29) at m = n = 0.5",
        (TSK5, lambda params: (0.5, 0.5)),
        weights=lambda f: closed_form.tsk5_weights(f, **half),
    ),
)


class TimesFile:
    """One line per tick: its time, s."""

    def __init__(self, path, header):
        self.path = path
        self.file = open(path, "w")

    def write(self, block):
        np.savetxt(self.file, block.t)
        self.file.flush()

    def close(self, end):
        if not self.file.closed:
            self.file.close()


register_sink("times", ".times.txt", TimesFile, lambda path: np.loadtxt(path, ndmin=1), 20.0)


class BallastParams(PayloadParams):
    """The payload's parameters, as this plugin's own model."""


MODULES.register(
    "ballast",
    dataclasses.replace(
        PAYLOAD, name="ballast", xml=str(models_dir() / "modules" / "payload.xml"), params=BallastParams
    ),
)


class ToyCase(Pluggable):
    """A scalar system x' = a x: stable when a < 0."""

    kind: Literal["toy"]
    name: str
    a: float


class ToyResult:
    def __init__(self, a):
        self.a = a

    def markdown(self) -> str:
        return f"x' = {self.a:g} x is {'stable' if self.a < 0 else 'not stable'}"

    def plot(self, directory: Path) -> list[Path]:
        return []


def analyse(case: ToyCase) -> ToyResult:
    return ToyResult(case.a)


CASES.register("toy", (ToyCase, analyse))


class TwoTickRate(Strict):
    """(q_k − q_{k−2})/2T."""

    kind: Literal["two_tick"] = "two_tick"


def two_tick(config, period, measurement_std):
    """x = (q_{k−1}, q_{k−2}); a reset at angle q and rate v starts it at (q, q − v·T)."""
    a = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    b, c = np.array([1.0, 0.0, 0.0]), np.array([0.0, -0.5 / period, 0.0])
    return RateFilter(period, a, b, c, 0.5 / period, np.array([1.0, 1.0, 0.0]), np.array([0.0, -period, 0.0]))


register_rate_estimator("two_tick", TwoTickRate, two_tick, {"kind": "two_tick"})


def _shuffled(seed: int, population: int, discrete: bool):
    import optuna

    return optuna.samplers.RandomSampler(seed=seed + 1)


register_sampler("shuffled", SamplerKind(_shuffled, "shuffled random sampling"))

"""Run an experiment suite: each robot's controllers in one lock-step batch, then the metrics."""

from __future__ import annotations

import dataclasses

from tqdm import tqdm

from mrrsim.analysis import Metrics, Window, metrics
from mrrsim.config.experiment import ExperimentConfig
from mrrsim.experiment.build import loop_settings, robot_description, runs
from mrrsim.robot import RobotReadout, build
from mrrsim.sim import Trace, simulate


@dataclasses.dataclass
class RunResult:
    """One robot × controller run: its metrics, or why it failed (then ``metrics`` is None).

    ``robot`` is the config's label: the standard robot's name, or an inline robot's name.
    """

    robot: str
    controller: str
    trace: Trace
    metrics: Metrics | None
    failure: str | None


def run_suite(config: ExperimentConfig, progress: bool = True) -> list[RunResult]:
    """Every robot × controller of ``config``, in config order."""
    settings = loop_settings(config)
    window = Window(config.window.start, config.window.end)
    descriptions = [robot_description(item) for item in config.robots]
    labels = [item if isinstance(item, str) else item.name for item in config.robots]
    results = []
    with tqdm(total=settings.n_ticks * len(descriptions), unit="tick", disable=not progress, desc=config.name) as bar:
        for r_index, description in enumerate(descriptions):
            model, _ = build(description)
            n_joints = RobotReadout.from_model(model).n_joints
            bar.set_postfix_str(description.name)
            traces = simulate(model, runs(config, r_index, n_joints), settings, config.sim.threads, on_tick=bar.update)
            bar.update(settings.n_ticks * (r_index + 1) - bar.n)
            for cfg, trace in zip(config.controllers, traces):
                failure = trace.failure
                m = None
                if failure is None:
                    try:
                        m = metrics(trace, window)
                    except ValueError as err:
                        failure = str(err)
                results.append(RunResult(labels[r_index], cfg.name, trace, m, failure))
    return results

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


def _structure(model) -> tuple[int, ...]:
    """What MjData's layout depends on: models with equal keys can share one Batch."""
    return (
        model.nq,
        model.nv,
        model.nu,
        model.na,
        model.nbody,
        model.njnt,
        model.ngeom,
        model.nsite,
        model.neq,
        model.nsensordata,
    )


def run_suite(config: ExperimentConfig, progress: bool = True) -> list[RunResult]:
    """Every robot × controller of ``config``, in config order.

    Robots that share a model structure (the parallel and perpendicular robots do) run in one
    lock-step batch, with their PD and TSK controllers in one vectorised controller group.
    """
    settings = loop_settings(config)
    window = Window(config.window.start, config.window.end)
    descriptions = [robot_description(item) for item in config.robots]
    labels = [item if isinstance(item, str) else item.name for item in config.robots]
    models = [build(d)[0] for d in descriptions]
    families: dict[tuple[int, ...], list[int]] = {}
    for r_index, model in enumerate(models):
        families.setdefault(_structure(model), []).append(r_index)
    by_key: dict[tuple[int, int], RunResult] = {}
    with tqdm(total=settings.n_ticks * len(families), unit="tick", disable=not progress, desc=config.name) as bar:
        for robot_indices in families.values():
            n_joints = RobotReadout.from_model(models[robot_indices[0]]).n_joints
            bar.set_postfix_str(", ".join(descriptions[r].name for r in robot_indices))
            plan = runs(config, robot_indices, n_joints)
            run_models = [models[r] for r in robot_indices for _ in config.controllers]
            traces = simulate(run_models, plan, settings, config.sim.threads, on_tick=bar.update)
            pairs = [(r, c) for r in robot_indices for c in range(len(config.controllers))]
            for (r_index, c_index), trace in zip(pairs, traces):
                failure, m = trace.failure, None
                if failure is None:
                    try:
                        m = metrics(trace, window)
                    except ValueError as err:
                        failure = str(err)
                by_key[r_index, c_index] = RunResult(
                    labels[r_index], config.controllers[c_index].name, trace, m, failure
                )
    return [by_key[r, c] for r in range(len(models)) for c in range(len(config.controllers))]

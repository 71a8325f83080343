"""A calibration's protocol on each chosen plant: the thesis's Sec. 4.4.1 as a procedure.

Per plant, its experiment (the protocol's experiment with the plant's keys and gains) gets one
tuning study of the protocol's controller (its shared-block keys, e.g. m and n of IT2 fixed) under
the effort rule against the plant's own baseline; every plant's study runs in the same lock-step
generations. The tuned values are then written into the shared tuning block and every controller
of the experiment runs once with them (T1 through k = m + n, the varying controllers with the same
m and n, as the thesis defines them).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import yaml

from mrrsim.analysis.metrics import pim
from mrrsim.config.calibrate import CalibrateConfig
from mrrsim.config.overrides import set_key
from mrrsim.config.tune import TuneConfig, TunedController
from mrrsim.sweep.points import resolved_base
from mrrsim.tune.engine import Evaluations, Setup, open_studies, tune_groups
from mrrsim.tune.plants import Plant, plant_document, plant_id
from mrrsim.tune.score import record_failure
from mrrsim.tune.space import point
from mrrsim.tune.study import JOURNAL


@dataclasses.dataclass(frozen=True)
class PlantResult:
    """One plant's protocol: the tuned values (None if no candidate was feasible) and every
    controller's MSE per robot (deg², per joint) with the tuned values."""

    plant: Plant
    name: str
    tuned: dict[str, Any] | None
    """The protocol's keys and values as its space maps the best candidate (listed, whole, coupled)."""
    mse: dict[str, dict[str, list[float]]] | None
    """robot → controller → MSE per joint; None if the comparison run failed."""

    def pim(self, robot: str, controller: str, baseline: str) -> list[float]:
        """(MSE_baseline − MSE_c) / MSE_baseline × 100 per joint, as Tables 4.3/4.4 compute it."""
        return list(pim(self.mse[robot][baseline], self.mse[robot][controller]))


@dataclasses.dataclass(frozen=True)
class ProtocolOutcome:
    results: list[PlantResult]
    controllers: list[str]
    baseline: str
    tuned: str
    files: list[Path]


def protocol_tune(config: CalibrateConfig, name: str, experiment: Path) -> TuneConfig:
    """The protocol's tuning of its controller (its space, objective, effort, budget, sampler) on
    the experiment file ``experiment``."""
    protocol = config.protocol
    return TuneConfig(
        name=name,
        base=str(experiment),
        controllers=[TunedController(name=protocol.tuned, label=f"{protocol.tuned} tuned", space=protocol.space)],
        objective=protocol.objective,
        effort=protocol.effort,
        budget=protocol.budget,
        sampler=protocol.sampler,
        batch_points=config.batch_points,
    )


def check_protocol(config: CalibrateConfig, config_dir: Path) -> None:
    """The protocol's tuning built on its own experiment (before any plant is known), so that a bad
    key of its space, objective or experiment fails before the calibration's first evaluation, not
    after its localise and map phases; nothing without a protocol."""
    if config.protocol is not None:
        experiment = (config_dir / config.protocol.experiment).resolve()
        Setup(protocol_tune(config, f"{config.name}-protocol", experiment), experiment.parent)


def run_protocol(
    config: CalibrateConfig,
    config_dir: Path,
    directory: Path,
    chosen: list[Plant],
    evaluations: Evaluations,
    progress: bool,
) -> ProtocolOutcome:
    """Tune the protocol's controller on every plant of ``chosen``, then compare every controller."""
    protocol = config.protocol
    base = resolved_base((config_dir / protocol.experiment).resolve(), {}, config.plugins)
    folder = directory / "protocol"
    folder.mkdir(parents=True, exist_ok=True)
    groups, names = [], []
    for plant in chosen:  # named by the plant, so that a resume with more plants keeps each one's study
        name = plant_id(plant)
        document = dict(plant_document(plant, base), name=f"{config.name}-{name}")
        path = folder / f"{name}.yaml"
        path.write_text(yaml.safe_dump(document, sort_keys=False, allow_unicode=True))
        setup = Setup(protocol_tune(config, f"{config.name}-{name}", path.resolve()), folder)
        groups.append((setup, open_studies(setup, directory / JOURNAL, False)))
        names.append(name)
    tune_groups(groups, evaluations, progress, f"protocol {config.name}")

    tuned, points = [], []
    for (setup, [study]), name in zip(groups, names):
        best = study.best()
        values = None if best is None else study.space.settings(best.params)  # not the optimiser's raw numbers
        tuned.append(values)
        if values is not None:
            document = dict(setup.base)
            for key, value in values.items():
                set_key(document, key, value)
            points.append(point(document, {"phase": "protocol", "plant": name}, f"protocol {name}"))
    records = iter(evaluations.run(points))
    results = []
    for plant, name, values in zip(chosen, names, tuned):
        record = next(records) if values is not None else None
        results.append(PlantResult(plant, name, values, _mse(record)))
    controllers = [c["name"] for c in base["controllers"]]
    baseline = base.get("baseline", "PD")
    outcome = ProtocolOutcome(results, controllers, baseline, protocol.tuned, [])
    files = [_write_csv(outcome, folder / "results.csv")]
    return dataclasses.replace(outcome, files=files)


def _mse(record: dict[str, Any] | None) -> dict[str, dict[str, list[float]]] | None:
    if record_failure(record) is not None:
        return None
    out: dict[str, dict[str, list[float]]] = {}
    for run in record["runs"]:
        out.setdefault(run["robot"], {})[run["controller"]] = list(run["mse_deg2"])
    return out


def _write_csv(outcome: ProtocolOutcome, path: Path) -> Path:
    lines = ["plant,variant,tuned,robot,controller,joint,mse_deg2,pim_percent"]
    for r in outcome.results:
        tuned = ";".join(f"{k}={v:.6g}" for k, v in (r.tuned or {}).items())
        for robot, controllers in (r.mse or {}).items():
            for controller, mse in controllers.items():
                pim = r.pim(robot, controller, outcome.baseline)
                for j, value in enumerate(mse):
                    lines.append(f"{r.name},{r.plant.variant},{tuned},{robot},{controller},{j + 1},{value:.6g},{pim[j]:.4g}")
    path.write_text("\n".join(lines) + "\n")
    return path

"""``mrrsim identify``: a config's robot fitted to its recordings, written to a directory.

The directory holds ``parameters.md`` (each parameter: the robot's value, the estimate, its
interval and whether the data identify it; residuals before and after), ``results.json`` (the
same, and the fitted initial states), ``identified.yaml`` (the identified robot, which ``mrrsim
run`` takes by path: parameters the data do not identify keep the robot's value), ``fit.png``
(measured against replayed q per joint, before and after), sysid's ``report.html`` and the
resolved ``config.yaml``.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any, Sequence

import yaml

from mrrsim.config.identify import IdentifyConfig, load_identify
from mrrsim.experiment.build import robot_description
from mrrsim.identify.fit import FitResult, fit, quiet_sysid
from mrrsim.identify.logs import LogError, read_log
from mrrsim.identify.plant import PAYLOAD_KEY, PlantModel, plant_model
from mrrsim.record.results import new_run_dir
from mrrsim.robot import FileRobot, robot_spec


@dataclasses.dataclass(frozen=True)
class IdentifyOutcome:
    """What :func:`identify` did: the fit, where it wrote, and the identified robot's file."""

    result: FitResult
    """The fit."""
    directory: Path
    """The identification's directory."""
    files: list[Path]
    """The files written."""
    robot: Path
    """The identified robot's YAML."""


def identified_robot(item: Any, plant: PlantModel, result: FitResult) -> dict[str, Any]:
    """The robot document with every identified parameter set (the others keep their values)."""
    description = robot_description(item)
    document = description.model_dump(mode="json", exclude_none=True)
    document["name"] = f"{description.name}_identified"
    for estimate in result.estimates:
        if not estimate.identified:
            continue
        if estimate.key == PAYLOAD_KEY:
            document["payload"] = {**(document.get("payload") or {}), "mass": estimate.value}
            continue
        _, label, key = estimate.key.split(".")
        if isinstance(description, FileRobot):
            name = plant.joint_names[plant.labels.index(label)]
            entry = next(j for j in document["joints"] if j["name"] == name)
            entry[key] = estimate.value
        else:
            document.setdefault("joints", {}).setdefault(label, {})[key] = estimate.value
    return document


def table(result: FitResult) -> str:
    """The estimates and residuals as Markdown."""
    level = f"{100 * (1 - result.alpha):g} %"
    lines = [
        f"| parameter | unit | robot's value | estimate | ± ({level}) | status |",
        "| --- | --- | ---: | ---: | ---: | --- |",
    ]
    for e in result.estimates:
        lines.append(f"| {e.key} | {e.unit} | {e.nominal:.6g} | {e.value:.6g} | {e.interval:.3g} | {e.status} |")
    lines += ["", "| recording | joint | RMS q residual before (rad) | after (rad) |", "| --- | --- | ---: | ---: |"]
    for r, log in enumerate(result.logs):
        for k, label in enumerate(result.labels):
            lines.append(f"| {Path(log.source).name} | {label} | {result.rms_before[r, k]:.4g} | {result.rms_after[r, k]:.4g} |")
    lines += ["", f"Condition number of the Jacobian at the optimum, columns in units of the bounds' widths: {result.condition:.3g}."]
    return "\n".join(lines) + "\n"


def recording_path(directory: Path, path: str) -> Path:
    """``path`` relative to ``directory``; a glob pattern names its last match in sorted order (the
    newest of mrrsim's timestamped run directories)."""
    if not any(c in path for c in "*?["):
        return directory / path
    matches = sorted(directory.glob(path)) if not Path(path).is_absolute() else sorted(Path("/").glob(path[1:]))
    if not matches:
        raise LogError(f"{directory / path}: no recording matches")
    return matches[-1]


def prepare(config: IdentifyConfig, directory: Path) -> tuple[PlantModel, dict[str, tuple[float, float]], list[Path]]:
    """What a fit of ``config`` (whose file lies in ``directory``) needs before it reads a log: the
    identification model, every key's bounds (``*`` spelled out) and the recordings' paths; an error
    for a key the robot lacks or a recording that is not there."""
    plant = plant_model(robot_spec(robot_description(config.robot)), config.physics_dt)
    bounds: dict[str, tuple[float, float]] = {}
    for p in config.parameters:
        for key in plant.expand(p.key):
            bounds[key] = (p.low, p.high)
    paths = [recording_path(directory, r.path) for r in config.recordings]
    for path in paths:
        if not path.is_file():
            raise LogError(f"{path}: no such recording")
    return plant, bounds, paths


def check_identify(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[str, list[str]]:
    """``mrrsim validate``'s check of an identification: its keys on the robot, and each recording
    opened and read as ``identify`` reads it (its format, columns and joints); a summary line."""
    config = load_identify(path, plugins, overrides)
    plant, bounds, paths = prepare(config, Path(path).resolve().parent)
    logs = [read_log(p, plant.labels, r.topic) for p, r in zip(paths, config.recordings)]  # as identify reads them
    samples = sum(len(log.t) for log in logs)
    return f"{len(bounds)} parameter(s) from {len(paths)} recording(s), {samples} samples of joints {', '.join(plant.labels)}", []


def identify(config: IdentifyConfig, directory: Path, logs_root: Path) -> IdentifyOutcome:
    """Fit ``config`` (whose file lies in ``directory``) and write the outputs under ``logs_root``.

    Parameters
    ----------
    config
        The identification config.
    directory
        The directory its file lies in (relative paths start there).
    logs_root
        Where its run directory is made.
    """
    plant, bounds, paths = prepare(config, directory)
    logs = [read_log(path, plant.labels, r.topic) for path, r in zip(paths, config.recordings)]
    result = fit(plant, logs, bounds, config.alpha, config.max_iters)
    out = new_run_dir(logs_root, f"identify-{config.name}")
    files = [out / "config.yaml", out / "parameters.md", out / "results.json", out / "identified.yaml"]
    files[0].write_text(yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False))
    files[1].write_text(table(result))
    summary = {
        "alpha": result.alpha,
        "condition": result.condition,
        "parameters": [
            dataclasses.asdict(e) | {"identified": e.identified, "interval": e.interval if e.interval < float("inf") else None}
            for e in result.estimates
        ],
        "rms_before_rad": result.rms_before.tolist(),
        "rms_after_rad": result.rms_after.tolist(),
        "initial_states": result.initial,
        "recordings": [log.source for log in logs],
    }
    files[2].write_text(json.dumps(summary, indent=2, default=float))
    files[3].write_text(yaml.safe_dump(identified_robot(config.robot, plant, result), sort_keys=False))
    files.append(result.plot(out / "fit.png"))
    files.append(_report(result, out))
    return IdentifyOutcome(result, out, files, files[3])


def _report(result: FitResult, out: Path) -> Path:
    from mujoco import sysid

    with quiet_sysid():
        sysid.default_report(**result.sysid, title="mrrsim identify", save_path=out, generate_videos=False)
    return out / "report.html"

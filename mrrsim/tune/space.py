"""What a study varies and runs: a tuned controller's search space on its own config entry, the
candidate entries made from it, and the experiment documents of a condition and seed."""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

from mrrsim.config import ConfigError, ExperimentConfig, validate
from mrrsim.config.overrides import set_key
from mrrsim.config.tune import Condition, Parameter, TunedController
from mrrsim.sweep import Point
from mrrsim.sweep.points import config_key


@dataclasses.dataclass(frozen=True)
class Space:
    """A controller's search space: its base entry as a document (the tuned tuning keys written
    out), the parameters, and their hand-tuned values, where every study starts."""

    tuned: TunedController
    entry: dict[str, Any]
    start: dict[str, float]

    @property
    def parameters(self) -> list[Parameter]:
        return self.tuned.space

    def candidate(self, params: dict[str, float]) -> dict[str, Any]:
        """The tuned controller's entry with ``params`` (by key), named by its label."""
        entry = copy.deepcopy(self.entry)
        entry["name"] = self.tuned.tuned_name
        for key, value in params.items():
            set_key(entry, key, float(value))
        return entry


def _value_at(entry: dict[str, Any], key: str, n_joints: int, where: str) -> Any:
    """The value at dotted ``key`` of ``entry``; a number given once for all joints becomes a
    list of ``n_joints`` (in ``entry``) where the key indexes it."""
    node: Any = entry
    parts = key.split(".")
    for depth, part in enumerate(parts):
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise ConfigError(f"{where}: {'.'.join(parts[: depth + 1])} is not an index of a list of {len(node)}")
            node = node[int(part)]
        elif isinstance(node, dict):
            if part not in node:
                known = ", ".join(sorted(node)) or "none"
                raise ConfigError(f"{where}: unknown key {'.'.join(parts[: depth + 1])} (keys there: {known})")
            if depth + 1 < len(parts) and parts[depth + 1].isdigit() and _is_number(node[part]):
                node[part] = [node[part]] * n_joints
            node = node[part]
        else:
            raise ConfigError(f"{where}: {'.'.join(parts[:depth])} is a value, not a mapping or list")
    if not _is_number(node):
        raise ConfigError(f"{where}: {key} is {node!r}, not a number")
    return float(node)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def resolve_space(tuned: TunedController, config: ExperimentConfig, n_joints: int) -> Space:
    """``tuned``'s space on its entry in ``config``: every key must name a number of the entry
    (a ``tuning.*`` key the value the controller runs with), and its hand-tuned value must lie
    within the bounds."""
    entries = {c.name: c for c in config.controllers}
    if tuned.name not in entries:
        raise ConfigError(f"controllers: {tuned.name!r} is not a controller of the base ({sorted(entries)})")
    if tuned.tuned_name in entries:
        raise ConfigError(f"controllers: the label {tuned.tuned_name!r} is a controller of the base already")
    controller = entries[tuned.name]
    entry = controller.model_dump(mode="json", by_alias=True, exclude_none=True)
    runs_with = controller.tuned(config.tuning).model_dump(mode="json")
    start = {}
    for parameter in tuned.space:
        where = f"controllers[{tuned.name}].space {parameter.key}"
        head = parameter.key.split(".")[0]
        if head == "tuning":
            name = parameter.key.split(".")[1] if "." in parameter.key else ""
            if name not in runs_with:
                raise ConfigError(f"{where}: unknown key tuning.{name} (keys there: {', '.join(sorted(runs_with))})")
            entry.setdefault("tuning", {}).setdefault(name, runs_with[name])
        value = _value_at(entry, parameter.key, n_joints, where)
        if not parameter.low <= value <= parameter.high:
            raise ConfigError(
                f"{where}: the hand-tuned value {value:g}, where the study starts, is outside "
                f"[{parameter.low:g}, {parameter.high:g}]"
            )
        start[parameter.key] = value
    return Space(tuned, entry, start)


def experiment_document(
    base: dict[str, Any], condition: Condition, seed: int, controllers: list[dict[str, Any]], baseline: str
) -> dict[str, Any]:
    """The base under ``condition`` with ``seed``, running ``controllers`` (entries as documents)."""
    data = copy.deepcopy(base)
    for key, value in condition.set.items():
        set_key(data, key, value, f"condition {condition.name}: ")
    data.update(seed=seed, controllers=controllers, baseline=baseline)
    return data


def point(document: dict[str, Any], values: dict[str, Any], source: str) -> Point:
    """An experiment document as a sweep point (raises ConfigError naming ``source`` if invalid)."""
    config = validate(document, ExperimentConfig, source)
    return Point(values, config, config_key(config))

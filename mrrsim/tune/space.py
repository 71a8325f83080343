"""What a study varies and runs: a tuned controller's search space on its own config entry and on
the experiment's keys (its plant, loop and sensor), the candidate entries and experiment keys made
from it, and the experiment documents of a condition and seed."""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

from mrrsim.config import ConfigError, ExperimentConfig, validate
from mrrsim.config.overrides import set_key
from mrrsim.config.tune import CONTROLLER_KEYS, Condition, Parameter, TunedController
from mrrsim.control import validate_controller
from mrrsim.control.model_terms import ModelScale, needs_of
from mrrsim.sweep import Point
from mrrsim.sweep.points import config_key


@dataclasses.dataclass(frozen=True)
class Space:
    """A controller's search space: its base entry as a document (the tuned tuning keys written
    out), the parameters, their hand-tuned values, where every study starts, and the base
    experiment's values of the keys that coupled keys multiply by (``per``)."""

    tuned: TunedController
    entry: dict[str, Any]
    start: dict[str, float]
    per: dict[str, float] = dataclasses.field(default_factory=dict)

    @property
    def parameters(self) -> list[Parameter]:
        return self.tuned.space

    def _settings(self, params: dict[str, float], scope: str) -> dict[str, Any]:
        """``scope``'s keys and values that ``params`` (by parameter key) set, the coupled ones included."""
        world = {p.key: _number(params[p.key], p) for p in self.parameters if p.scope == "experiment"}
        out = {}
        for p in self.parameters:
            value = params[p.key]
            if p.scope == scope:
                out[p.key] = _number(value, p)
            for c in p.coupled:
                if c.scope == scope:
                    out[c.key] = c.factor * float(value) * (1.0 if c.per is None else world.get(c.per, self.per.get(c.per)))
        return out

    def candidate(self, params: dict[str, float]) -> dict[str, Any]:
        """The tuned controller's entry with ``params`` (by key), named by its label."""
        entry = copy.deepcopy(self.entry)
        entry["name"] = self.tuned.tuned_name
        for key, value in self._settings(params, "controller").items():
            set_key(entry, key, value)
        return entry

    def world(self, params: dict[str, float]) -> dict[str, Any]:
        """The experiment keys and values that ``params`` set (the plant, loop or sensor)."""
        return self._settings(params, "experiment")

    def settings(self, params: dict[str, float]) -> dict[str, Any]:
        """Every key and value that ``params`` (the optimiser's, by parameter key) set, of either
        scope, through the space's mapping: a listed value for its index, a whole number rounded, a
        coupled key set from its parameter."""
        return {**self._settings(params, "controller"), **self._settings(params, "experiment")}


def _number(value: float, parameter: Parameter) -> float | int:
    """A sampled value as the key takes it: a whole number, a listed value (sampled as its index), or a float."""
    if parameter.values is not None:
        return parameter.values[int(value)]
    return int(round(value)) if parameter.integer else float(value)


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


def _experiment_value(document: Any, key: str) -> float | None:
    """The number at dotted ``key`` of an experiment document (``*`` or a name enters a list, all
    its elements agreeing), or None where there is none."""
    nodes = [document]
    for part in key.split("."):
        found = []
        for node in nodes:
            if isinstance(node, dict) and part in node:
                found.append(node[part])
            elif isinstance(node, list):
                if part == "*":
                    found += node
                elif part.isdigit() and int(part) < len(node):
                    found.append(node[int(part)])
                else:
                    found += [n for n in node if isinstance(n, dict) and n.get("name") == part]
        nodes = found
    values = {float(n) for n in nodes if _is_number(n)}
    return values.pop() if len(values) == 1 and len(nodes) >= 1 else None


def resolve_space(
    tuned: TunedController, config: ExperimentConfig, n_joints: int, base: dict[str, Any] | None = None
) -> Space:
    """``tuned``'s space on its entry in ``config`` (whose document, before validation, is ``base``):
    every controller key must name a number of the entry (a ``tuning.*`` key the value the
    controller runs with); an experiment key starts at ``start``, else the experiment's value, else
    the middle of its bounds; every start must lie within the bounds, and a coupled key's ``per``
    must name a number of the experiment."""
    entries = {c.name: c for c in config.controllers}
    if tuned.name not in entries:
        raise ConfigError(f"controllers: {tuned.name!r} is not a controller of the base ({sorted(entries)})")
    if tuned.tuned_name in entries:
        raise ConfigError(f"controllers: the label {tuned.tuned_name!r} is a controller of the base already")
    controller = entries[tuned.name]
    entry = controller.model_dump(mode="json", by_alias=True, exclude_none=True)
    runs_with = controller.tuned(config.tuning).model_dump(mode="json")
    dumped = config.model_dump(mode="json", by_alias=True)

    def experiment_value(key: str) -> float | None:  # as written, else as validated (its defaults)
        written = _experiment_value(base, key) if base is not None else None
        return _experiment_value(dumped, key) if written is None else written

    start, per = {}, {}
    for parameter in tuned.space:
        where = f"controllers[{tuned.name}].space {parameter.key}"
        for coupled in parameter.coupled:
            if coupled.per is not None:
                value = experiment_value(coupled.per)
                if value is None:
                    raise ConfigError(f"{where}: coupled {coupled.key}: per {coupled.per} is not a number of the experiment")
                per[coupled.per] = value
        if parameter.scope == "experiment":
            if parameter.key.split(".")[0] in CONTROLLER_KEYS:
                raise ConfigError(f"{where}: scope: experiment sets the world, not the controllers (a controller key)")
            value = parameter.start if parameter.start is not None else experiment_value(parameter.key)
            value = parameter.middle if value is None else value
            if not parameter.contains(value):
                raise ConfigError(f"{where}: the start {value:g} is not one of the values it may take {parameter.bounds}")
            start[parameter.key] = _sampled(value, parameter)
            continue
        value = _entry_value(entry, runs_with, parameter.key, n_joints, where)
        value = value if parameter.start is None else parameter.start
        if not parameter.contains(value):
            low, high = parameter.bounds
            raise ConfigError(
                f"{where}: the hand-tuned value {value:g}, where the study starts, is outside [{low:g}, {high:g}]"
                + (f" or not one of {parameter.values}" if parameter.values is not None else "")
            )
        start[parameter.key] = _sampled(value, parameter)
    for parameter in tuned.space:  # a coupled controller key must be a number of the entry too
        for coupled in parameter.coupled:
            if coupled.scope == "controller":
                where = f"controllers[{tuned.name}].space {parameter.key}: coupled"
                _entry_value(entry, runs_with, coupled.key, n_joints, where)
    return Space(tuned, entry, start, per)


def _sampled(value: float, parameter: Parameter) -> float:
    """A value as the study samples it: a listed value as its index."""
    return float(parameter.values.index(value)) if parameter.values is not None else value


def _entry_value(entry: dict[str, Any], runs_with: dict[str, Any], key: str, n_joints: int, where: str) -> float:
    """The number at ``key`` of the controller's ``entry``; a ``tuning.*`` key is first written
    into the entry from the value the controller runs with (``runs_with``)."""
    if key.split(".")[0] == "tuning":
        name = key.split(".")[1] if "." in key else ""
        if name not in runs_with:
            raise ConfigError(f"{where}: unknown key tuning.{name} (keys there: {', '.join(sorted(runs_with))})")
        entry.setdefault("tuning", {}).setdefault(name, runs_with[name])
    return _value_at(entry, key, n_joints, where)


def experiment_document(
    base: dict[str, Any],
    condition: Condition,
    seed: int,
    controllers: list[dict[str, Any]],
    baseline: str,
    world: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The base with a candidate's experiment keys ``world``, under ``condition`` with ``seed``,
    running ``controllers`` (entries as documents)."""
    data = copy.deepcopy(base)
    for key, value in (world or {}).items():
        set_key(data, key, value, "space: ")
    for key, value in condition.set.items():
        set_key(data, key, value, f"condition {condition.name}: ")
    if condition.model_scale is not None:
        controllers = [wrong_model(entry, condition.model_scale) for entry in controllers]
    data.update(seed=seed, controllers=controllers, baseline=baseline)
    return data


def wrong_model(entry: dict[str, Any], scale: ModelScale) -> dict[str, Any]:
    """A controller entry (a document) whose model, if its law needs one, is scaled by ``scale`` on
    top of its own ``model.scale``; any other entry as it is."""
    if not needs_of(validate_controller(entry)):
        return entry
    model = dict(entry.get("model") or {})
    own = model.get("scale") or {}
    model["scale"] = {key: own.get(key, 1.0) * factor for key, factor in scale.model_dump().items()}
    return {**entry, "model": model}


def point(document: dict[str, Any], values: dict[str, Any], source: str) -> Point:
    """An experiment document as a sweep point (raises ConfigError naming ``source`` if invalid)."""
    config = validate(document, ExperimentConfig, source)
    return Point(values, config, config_key(config))

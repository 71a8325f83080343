"""The config reference: every field of the experiment and robot schemas, with its type,
default, bounds and meaning (units in the meaning), generated from the pydantic models.

``python scripts/build_docs.py`` writes it to docs/config-reference.md; a test fails when the
file is stale.
"""

from __future__ import annotations

import types
import typing

import annotated_types as at
from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from mrrsim.config.experiment import ExperimentConfig
from mrrsim.config.robustness import FunctionExample, PlantExample
from mrrsim.config.sweep import SweepConfig
from mrrsim.config.tune import TuneConfig
from mrrsim.config.calibrate import CalibrateConfig
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.control import CONTROLLERS, RATE_ESTIMATORS
from mrrsim.config.identify import IdentifyConfig
from mrrsim.robot import MODULES, FileRobot, RobotDescription
from mrrsim.robot.description import module_spec_model


def _models(annotation: typing.Any) -> list[type[BaseModel]]:
    """The pydantic models an annotation refers to, in order of appearance."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    for arg in typing.get_args(annotation):
        out += _models(arg)
    return out


def _type_name(annotation: typing.Any) -> str:
    """A short readable type: ``float | list[float]``, ``list[PDController | …]``."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        return _type_name(args[0])
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_name(a) for a in args)
    if origin is typing.Literal:
        return " | ".join(repr(a) for a in args)
    if origin is not None:
        return f"{getattr(origin, '__name__', str(origin))}[{', '.join(_type_name(a) for a in args)}]"
    if annotation is type(None):
        return "null"
    return getattr(annotation, "__name__", str(annotation))


def _bounds(metadata: list[typing.Any]) -> str:
    names = ((at.Gt, ">", "gt"), (at.Ge, "≥", "ge"), (at.Lt, "<", "lt"), (at.Le, "≤", "le"))
    parts = []
    for m in metadata:
        for cls, sign, attr in names:
            if isinstance(m, cls):
                parts.append(f"{sign} {getattr(m, attr)}")
        if type(m).__name__ == "MinLen":
            parts.append(f"at least {m.min_length} item(s)")
        if type(m).__name__ == "MaxLen":
            parts.append(f"at most {m.max_length} item(s)")
        if hasattr(m, "pattern") and m.pattern:
            parts.append(f"matches `{m.pattern}`")
    return ", ".join(parts)


def _default(field) -> str:
    if field.default is PydanticUndefined and field.default_factory is None:
        return "required"
    value = field.default_factory() if field.default_factory is not None else field.default
    if isinstance(value, BaseModel):
        return "(defaults below)"
    return f"`{value!r}`"


def _doc(cls: type[BaseModel]) -> str:
    return " ".join((cls.__doc__ or "").split())


def reference_markdown() -> str:
    """The whole reference as Markdown."""
    seen: list[type[BaseModel]] = []
    queue = [
        ExperimentConfig,
        *(k.config for k in CONTROLLERS.values() if k.config.__module__.startswith("mrrsim.")),  # mrrsim's own types
        *(k.config for k in RATE_ESTIMATORS.values() if k.config.__module__.startswith("mrrsim.")),
        RobotDescription,
        *(module_spec_model(k) for k in MODULES.values() if k.params.__module__.startswith("mrrsim.")),
        FileRobot,
        SisoStabilityCase,
        PendulumCase,
        TsCase,
        FunctionExample,
        PlantExample,
        SweepConfig,
        TuneConfig,
        CalibrateConfig,
        IdentifyConfig,
    ]
    while queue:
        cls = queue.pop(0)
        if cls in seen:
            continue
        seen.append(cls)
        for field in cls.model_fields.values():
            queue += [m for m in _models(field.annotation) if m not in seen]
    lines = [
        "# Config reference",
        "",
        "Generated from the pydantic models by `python scripts/build_docs.py`; do not edit by hand.",
        "Units are SI unless a field's name says otherwise (`_deg`, `_deg_s`, `_hz`). Unknown keys are errors.",
        "An experiment config may start from another: `extends: other.yaml` (relative to it) takes that",
        "experiment, and each top-level key the config gives replaces the other's whole",
        "(`configs/baselines.yaml` extends `configs/paper.yaml`).",
        "",
    ]
    for cls in seen:
        lines += [f"## {cls.__name__}", ""]
        if _doc(cls):
            lines += [_doc(cls), ""]
        lines += ["| field | type | default | bounds | meaning |", "| --- | --- | --- | --- | --- |"]
        for name, field in cls.model_fields.items():
            shown = field.alias or name
            cells = [
                f"`{shown}`",
                _type_name(field.annotation),
                _default(field),
                _bounds(field.metadata),
                field.description or "",
            ]
            lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
        lines.append("")
    return "\n".join(lines)

"""A user's control law, loaded by import path: ``type: custom, path: 'package.module:Class'``."""

from __future__ import annotations

import importlib
from typing import Any, ClassVar, Literal, Sequence

from pydantic import Field

from mrrsim.control.laws import ControlLaw
from mrrsim.control.registry import ControllerRow, register_controller
from mrrsim.control.schema import ControllerConfig


class CustomController(ControllerConfig):
    """A :class:`~mrrsim.control.ControlLaw` of the user's, made as ``Class(**params)``, one per run."""

    type: Literal["custom"] = Field(description="the registered controller type")
    path: str = Field(pattern=r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$", description="'package.module:Class' of a ControlLaw")
    params: dict[str, Any] = Field(default_factory=dict, description="keyword arguments of the class")

    tuning_keys: ClassVar[frozenset[str]] = frozenset()
    example: ClassVar[dict[str, Any]] = {
        "name": "mine",
        "type": "custom",
        "path": "mrrsim.control.pd:PD",
        "params": {"kp": 120.0, "kd": 12.0},
    }


def build_custom(rows: Sequence[ControllerRow], n_joints: int) -> ControlLaw:
    """The user's law for one run (custom laws do not stack: their structure is unknown)."""
    ((cfg, _),) = rows
    module, _, cls = cfg.path.partition(":")
    try:
        law = getattr(importlib.import_module(module), cls)(**cfg.params)
    except (ImportError, AttributeError) as err:
        raise ValueError(f"controller {cfg.name!r}: cannot load {cfg.path!r}: {err}") from None
    if not callable(law) or not hasattr(law, "reset"):
        raise ValueError(f"controller {cfg.name!r}: {cfg.path} is not a ControlLaw (needs reset() and __call__)")
    return law


register_controller("custom", CustomController, build_custom)

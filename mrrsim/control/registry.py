"""The registry of controller types: a config model and a builder from config rows to one law.

A controller type is one module that defines its config model (a subclass of
:class:`~mrrsim.control.schema.ControllerConfig` with ``type: Literal["name"]``) and a builder,
plus one line::

    register_controller("fuzzy_varying", VaryingFuzzyController, build_fuzzy_pd, stack_key=engine_of)

``build(rows, n_joints)`` returns one :class:`~mrrsim.control.laws.ControlLaw` whose row b is
the controller ``rows[b]`` (its config and the tuning it runs with). Controllers whose builders
are the same function and whose ``stack_key`` values are equal stack into one law; a type
without ``stack_key`` gets a law per run. The experiment config's ``controllers`` validate each
entry with the model its ``type`` names, so a type registered from anywhere, before the config
is read, is usable from YAML.
"""

from __future__ import annotations

import dataclasses
import typing
from typing import Any, Callable, Hashable, NamedTuple, Sequence

from mrrsim.control.laws import ControlLaw
from mrrsim.control.schema import ControllerConfig, TuningConfig
from mrrsim.registry import Registry


class ControllerRow(NamedTuple):
    """One controller as a builder sees it: its config entry and the tuning it runs with."""

    config: ControllerConfig
    tuning: TuningConfig


Builder = Callable[[Sequence[ControllerRow], int], ControlLaw]


@dataclasses.dataclass(frozen=True)
class ControllerType:
    name: str
    config: type[ControllerConfig]
    build: Builder
    stack_key: Callable[[ControllerRow], Hashable] | None = None
    """What rows must share to stack into one law; None: one law per run."""


CONTROLLERS: Registry[ControllerType] = Registry("controller type")


def register_controller(
    name: str,
    config: type[ControllerConfig],
    build: Builder,
    stack_key: Callable[[ControllerRow], Hashable] | None = None,
) -> ControllerType:
    """Register controller type ``name``; ``config.type`` must be ``Literal[name]``."""
    if not (isinstance(config, type) and issubclass(config, ControllerConfig)):
        raise TypeError(f"controller type {name!r}: its config must subclass ControllerConfig, got {config!r}")
    if typing.get_args(config.model_fields["type"].annotation) != (name,):
        raise ValueError(f"controller type {name!r}: {config.__name__}.type must be Literal[{name!r}]")
    return CONTROLLERS.register(name, ControllerType(name, config, build, stack_key))


def controller_type(name: str) -> ControllerType:
    """The registered type ``name``, with an error that lists the known ones."""
    return CONTROLLERS.resolve(name)


def validate_controller(value: Any) -> ControllerConfig:
    """A controller entry validated with the model its ``type`` names (the config layer's dispatch)."""
    if isinstance(value, ControllerConfig):
        return value
    if not isinstance(value, dict) or "type" not in value:
        raise ValueError(f"a controller entry needs a 'type', one of: {CONTROLLERS.listing()}")
    return controller_type(value["type"]).config.model_validate(value)

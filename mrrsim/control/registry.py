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
    """A registered controller type: its config model, the builder of its laws, and which rows stack into one
    law.

    Parameters
    ----------
    name
        The type's name, the value of ``type:`` in a config.
    config
        Its config model, a :class:`ControllerConfig` subclass.
    build
        ``build(rows, n_joints)``: one law for the rows that stack.
    stack_key
        Rows with equal keys are built into one law; None: each row its own.
    """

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
    """Register controller type ``name``; ``config.type`` must be ``Literal[name]``.

    Parameters
    ----------
    name
        The type's name, for ``type:`` in configs.
    config
        Its config model, subclassing :class:`ControllerConfig`.
    build
        ``build(rows, n_joints)``: one law for the rows that stack.
    stack_key
        Rows with equal keys are built into one law (vectorised); None: each row its own.
    """
    if not (isinstance(config, type) and issubclass(config, ControllerConfig)):
        raise TypeError(f"controller type {name!r}: its config must subclass ControllerConfig, got {config!r}")
    if typing.get_args(config.model_fields["type"].annotation) != (name,):
        raise ValueError(f"controller type {name!r}: {config.__name__}.type must be Literal[{name!r}]")
    return CONTROLLERS.register(name, ControllerType(name, config, build, stack_key))


def controller_type(name: str) -> ControllerType:
    """The registered type ``name``, with an error that lists the known ones.

    Parameters
    ----------
    name
        The type's name.
    """
    return CONTROLLERS.resolve(name)


def validate_controller(value: Any) -> ControllerConfig:
    """A controller entry validated with the model its ``type`` names (the config layer's dispatch).

    Parameters
    ----------
    value
        A controller entry of a config.
    """
    if isinstance(value, ControllerConfig):
        return value
    if not isinstance(value, dict) or "type" not in value:
        raise ValueError(f"a controller entry needs a 'type', one of: {CONTROLLERS.listing()}")
    return controller_type(value["type"]).config.model_validate(value)

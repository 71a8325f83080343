"""What every kind of robot module provides: its MJCF file, its parameters, and their mapping."""

from __future__ import annotations

import dataclasses
from typing import Callable

from dm_control import mjcf
from pydantic import BaseModel, ConfigDict


class ModuleParams(BaseModel):
    """Overrides of a module's MJCF values; a field left ``None`` keeps the file's value."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, use_attribute_docstrings=True)


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One physical parameter of a module, as the parameter table shows it."""

    name: str
    unit: str
    read: Callable[[mjcf.RootElement], float]


@dataclasses.dataclass(frozen=True)
class ModuleKind:
    """A kind of module: ``xml`` in ``models/modules/``, its ``Params``, and how to apply them.

    ``apply`` writes the non-``None`` overrides into a freshly loaded copy of the module's
    MJCF; ``parameters`` read the resulting values back for the parameter table.
    """

    name: str
    xml: str
    params: type[ModuleParams]
    apply: Callable[[mjcf.RootElement, ModuleParams], None]
    parameters: tuple[Parameter, ...]
    has_output: bool = True

    def table(self, part: mjcf.RootElement) -> list[tuple[str, float, str]]:
        return [(p.name, p.read(part), p.unit) for p in self.parameters]

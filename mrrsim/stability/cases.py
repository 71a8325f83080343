"""The stability cases ``mrrsim stability`` runs, by the ``kind`` of their config."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Protocol

from pydantic import BaseModel

from mrrsim.config import ConfigError, validate
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.registry import Registry, did_you_mean, plugins_loaded
from mrrsim.stability import car_case, chua_case, pendulum_case, siso_case


class CaseResult(Protocol):
    """What a case's ``analyse`` returns: its tables beside the thesis's, and its figures."""

    def markdown(self) -> str: ...

    def plot(self, directory: Path) -> list[Path]: ...


#: kind -> (config schema, analyse(case) -> CaseResult)
CASES: Registry[tuple[type[BaseModel], Callable[[Any], CaseResult]]] = Registry("stability case")
CASES.register("siso", (SisoStabilityCase, siso_case.analyse))
CASES.register("pendulum", (PendulumCase, pendulum_case.analyse))
CASES.register("car", (TsCase, car_case.analyse))
CASES.register("chua", (TsCase, chua_case.analyse))


def validate_case(data: Any, source: str) -> tuple[Any, Callable[[Any], CaseResult]]:
    """The case a stability config describes, validated with its kind's schema, and its ``analyse``."""
    kind = data.get("kind") if isinstance(data, dict) else None
    if kind not in CASES:
        raise ConfigError(
            f"{source}: kind: {kind!r} is not a stability case{did_you_mean(str(kind), CASES)}; one of: "
            f"{CASES.listing()}; {plugins_loaded()}"
        )
    schema, analyse = CASES[kind]
    if "plugins" not in schema.model_fields:  # a plugin's schema need not know the key; it was read
        data = {k: v for k, v in data.items() if k != "plugins"}
    return validate(data, schema, source), analyse


def run_case(data: Any, source: str) -> tuple[str, CaseResult]:
    """Validate and analyse one case: its name and its result."""
    case, analyse = validate_case(data, source)
    return case.name, analyse(case)


def write_case(result: CaseResult, directory: Path) -> list[Path]:
    """``report.md`` and the case's figures in ``directory``."""
    (directory / "report.md").write_text(result.markdown() + "\n")
    return result.plot(directory)

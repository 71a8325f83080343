"""The stability cases ``mrrsim stability`` runs, by the ``kind`` of their config."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Protocol, Sequence

from pydantic import BaseModel

from mrrsim.config import ConfigError, read_with_overrides, validate
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.registry import Registry, did_you_mean, plugins_loaded
from mrrsim.stability.cases import car, chua, pendulum, siso


class CaseResult(Protocol):
    """What a case's ``analyse`` returns: its tables beside the thesis's, and its figures."""

    def markdown(self) -> str: ...

    def plot(self, directory: Path) -> list[Path]: ...


#: kind -> (config schema, analyse(case) -> CaseResult)
CASES: Registry[tuple[type[BaseModel], Callable[[Any], CaseResult]]] = Registry("stability case")
CASES.register("siso", (SisoStabilityCase, siso.analyse))
CASES.register("pendulum", (PendulumCase, pendulum.analyse))
CASES.register("car", (TsCase, car.analyse))
CASES.register("chua", (TsCase, chua.analyse))


def case_schema(data: Any, source: str) -> type[BaseModel]:
    """The schema of the case a stability config describes, by its ``kind``: the stability kind's
    schema (:data:`mrrsim.config.kinds.CONFIG_KINDS`)."""
    kind = data.get("kind") if isinstance(data, dict) else None
    if kind not in CASES:
        raise ConfigError(
            f"{source}: kind: {kind!r} is not a stability case{did_you_mean(str(kind), CASES)}; one of: "
            f"{CASES.listing()}; {plugins_loaded()}"
        )
    return CASES[kind][0]


def known_keys(data: Any, schema: type[BaseModel]) -> Any:
    """The document without ``plugins:`` where the case's schema does not know the key (a plugin's
    schema need not; its plugins were loaded when it was read)."""
    return data if "plugins" in schema.model_fields else {k: v for k, v in data.items() if k != "plugins"}


def validate_case(data: Any, source: str) -> tuple[Any, Callable[[Any], CaseResult]]:
    """The case a stability config describes, validated with its kind's schema, and its ``analyse``."""
    schema = case_schema(data, source)
    return validate(known_keys(data, schema), schema, source), CASES[data["kind"]][1]


def check_case(path: str | Path, overrides: Sequence[str] = (), plugins: Sequence[str] = ()) -> tuple[str, list[str]]:
    """``mrrsim validate``'s check of a stability config: a summary line."""
    case, _ = validate_case(*read_with_overrides(path, overrides, plugins))
    return f"stability case {case.name} of kind {case.kind}", []


def run_case(data: Any, source: str) -> tuple[str, CaseResult]:
    """Validate and analyse one case: its name and its result."""
    case, analyse = validate_case(data, source)
    return case.name, analyse(case)


def write_case(result: CaseResult, directory: Path) -> list[Path]:
    """``report.md`` and the case's figures in ``directory``."""
    (directory / "report.md").write_text(result.markdown() + "\n")
    return result.plot(directory)

"""The stability cases ``mrrsim stability`` runs, by the ``kind`` of their config."""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Any

from pydantic import BaseModel

from mrrsim.config import ConfigError, validate
from mrrsim.config.stability import PendulumCase, SisoStabilityCase, TsCase
from mrrsim.stability import car_case, chua_case, pendulum_case, siso_case

#: kind -> (config schema, module with analyse(case), report_text(report), write_plots(report, dir))
CASES: dict[str, tuple[type[BaseModel], ModuleType]] = {
    "siso": (SisoStabilityCase, siso_case),
    "pendulum": (PendulumCase, pendulum_case),
    "car": (TsCase, car_case),
    "chua": (TsCase, chua_case),
}


def run_case(data: Any, source: str) -> tuple[str, str, Any, ModuleType]:
    """Validate and analyse one case: its name, the report's text, the report, its module."""
    kind = data.get("kind") if isinstance(data, dict) else None
    if kind not in CASES:
        raise ConfigError(f"{source}: kind: {kind!r} is not a stability case; one of {sorted(CASES)}")
    schema, module = CASES[kind]
    case = validate(data, schema, source)
    report = module.analyse(case)
    return case.name, module.report_text(report), report, module


def write_case(name: str, text: str, report: Any, module: ModuleType, directory: Path) -> list[Path]:
    (directory / "report.md").write_text(text + "\n")
    return module.write_plots(report, directory)

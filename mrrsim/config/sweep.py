"""Sweep configs (``configs/sweeps/*.yaml``): a base experiment and the axes to vary over it."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from mrrsim.control.schema import Strict as _Strict
from mrrsim.config.plugins import Pluggable


class Linspace(_Strict):
    """``num`` evenly spaced values from ``start`` to ``stop``, both included."""

    start: float
    stop: float
    num: int = Field(ge=2)


class RandomDraws(_Strict):
    """``draws`` values drawn uniformly from [low, high] (log-uniformly with ``log``; whole
    numbers low … high with ``integer``, e.g. for seeds), seeded by the sweep's seed and the
    axis's position."""

    low: float
    high: float
    draws: int = Field(ge=1)
    log: bool = False
    integer: bool = False

    @model_validator(mode="after")
    def _range(self) -> RandomDraws:
        if not self.low < self.high:
            raise ValueError("low must be < high")
        if self.log and (self.low <= 0 or self.integer):
            raise ValueError("log draws need low > 0 and are not integer")
        if self.integer and not (float(self.low).is_integer() and float(self.high).is_integer()):
            raise ValueError("integer draws need whole low and high")
        return self


class Axis(_Strict):
    """One swept config key and its values: a list, a grid, or random draws. The sweep's points
    are the Cartesian product of its axes."""

    key: str = Field(
        min_length=1,
        description="dotted experiment key; list elements by index, * (all) or name, "
        "e.g. tuning.m, robots.*.modules.payload.params.mass, seed",
    )
    label: str = Field("", description="column name in the results; default: the key")
    values: list[Any] | None = Field(None, description="the values, as given")
    linspace: Linspace | None = None
    random: RandomDraws | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> Axis:
        given = [k for k in ("values", "linspace", "random") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"axis {self.key!r} needs exactly one of values, linspace, random (got {given or 'none'})")
        if self.values is not None and not self.values:
            raise ValueError(f"axis {self.key!r}: values is empty")
        return self

    @property
    def name(self) -> str:
        return self.label or self.key


class PlotSpec(_Strict):
    """A figure of the results: ``heatmap`` of a metric over two axes (one figure per robot and
    controller, one panel per joint), ``line`` of a metric against one axis (one line per
    controller), or ``distribution`` of a metric over all points (one box per controller)."""

    kind: Literal["heatmap", "line", "distribution"]
    x: str | None = Field(None, description="axis name (heatmap, line)")
    y: str | None = Field(None, description="axis name (heatmap)")
    metric: Literal["mse_deg2", "pim_percent", "rms_torque_nm", "max_abs_error_deg"] = "mse_deg2"

    @model_validator(mode="after")
    def _axes(self) -> PlotSpec:
        need = {"heatmap": ("x", "y"), "line": ("x",), "distribution": ()}[self.kind]
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(f"a {self.kind} plot needs {' and '.join(missing)}")
        return self


class SweepConfig(Pluggable):
    """A parameter sweep or Monte-Carlo study over an experiment config."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", description="names the output directory")
    base: str = Field(description="the experiment config swept, a path relative to this file")
    set: dict[str, Any] = Field(
        default_factory=dict, description="keys set on the base before the axes (same dotted keys)"
    )
    axes: list[Axis] = Field(min_length=1)
    seed: int = Field(0, ge=0, description="seeds the random axes")
    batch_points: int = Field(100, ge=1, description="points per lock-step batch (one task on a worker)")
    plots: list[PlotSpec] = Field(default_factory=list)

    @model_validator(mode="after")
    def _check(self) -> SweepConfig:
        names = [a.name for a in self.axes]
        if len(set(names)) != len(names):
            raise ValueError(f"axis names must be unique, got {names}")
        for plot in self.plots:
            for axis in (plot.x, plot.y):
                if axis is not None and axis not in names:
                    raise ValueError(f"plot axis {axis!r} is not one of the axes {names}")
        return self

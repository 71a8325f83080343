"""The fixed base: a plate and pedestal welded to the world, with one output interface on top."""

from __future__ import annotations

from pydantic import Field

from mrrsim.robot.modules._kind import ModuleKind, ModuleParams, Parameter


class BaseParams(ModuleParams):
    height: float | None = Field(None, gt=0, description="height of the output interface above the floor, m")


def _apply(part, p: BaseParams) -> None:
    if p.height is not None:
        part.find("site", "mount_out").pos[2] = p.height


BASE = ModuleKind(
    name="base",
    xml="base.xml",
    params=BaseParams,
    apply=_apply,
    parameters=(Parameter("height", "m", lambda part: float(part.find("site", "mount_out").pos[2])),),
)

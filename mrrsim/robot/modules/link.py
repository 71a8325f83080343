"""The link module: a straight beam along the local x axis, output interface at its far end."""

from __future__ import annotations

from pydantic import Field

from mrrsim.robot.modules._kind import ModuleKind, ModuleParams, Parameter


class LinkParams(ModuleParams):
    length: float | None = Field(None, gt=0, description="distance from input to output interface, m")
    mass: float | None = Field(None, gt=0, description="mass of the link, kg")


def _apply(part, p: LinkParams) -> None:
    beam = part.find("geom", "beam")
    if p.length is not None:
        beam.size[0] = p.length / 2
        beam.pos[0] = p.length / 2
        part.find("site", "mount_out").pos[0] = p.length
    if p.mass is not None:
        beam.mass = p.mass


LINK = ModuleKind(
    name="link",
    xml="link.xml",
    params=LinkParams,
    apply=_apply,
    parameters=(
        Parameter("length", "m", lambda part: float(part.find("site", "mount_out").pos[0])),
        Parameter("mass", "kg", lambda part: float(part.find("geom", "beam").mass)),
    ),
)

"""The payload: a mass at the end of the arm, 6.8 kg by default (Sec. 4.4.1). Mass 0: no payload."""

from __future__ import annotations

from pydantic import Field

from mrrsim.robot.modules._kind import ModuleKind, ModuleParams, Parameter


class PayloadParams(ModuleParams):
    mass: float | None = Field(None, ge=0, description="payload mass, kg; 0 means no payload")


def _apply(part, p: PayloadParams) -> None:
    if p.mass is not None:
        part.find("geom", "mass").mass = p.mass


PAYLOAD = ModuleKind(
    name="payload",
    xml="payload.xml",
    params=PayloadParams,
    apply=_apply,
    parameters=(Parameter("mass", "kg", lambda part: float(part.find("geom", "mass").mass)),),
    has_output=False,
)

"""The registry of module kinds. A new kind is one file here plus one entry in ``MODULES``."""

from mrrsim.robot.modules._kind import ModuleKind, ModuleParams, Parameter
from mrrsim.robot.modules.base import BASE
from mrrsim.robot.modules.joint import JOINT
from mrrsim.robot.modules.link import LINK
from mrrsim.robot.modules.payload import PAYLOAD

MODULES: dict[str, ModuleKind] = {kind.name: kind for kind in (BASE, JOINT, LINK, PAYLOAD)}

__all__ = ["MODULES", "ModuleKind", "ModuleParams", "Parameter"]

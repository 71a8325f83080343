"""The registry of module kinds. A new kind is one file here plus one registration line below."""

from mrrsim.robot.modules._kind import ModuleKind, ModuleParams, Parameter
from mrrsim.robot.modules.base import BASE
from mrrsim.robot.modules.joint import JOINT
from mrrsim.robot.modules.link import LINK
from mrrsim.robot.modules.payload import PAYLOAD

from mrrsim.registry import Registry

MODULES: Registry[ModuleKind] = Registry("robot module")
for _kind in (BASE, JOINT, LINK, PAYLOAD):
    MODULES.register(_kind.name, _kind)

__all__ = ["MODULES", "ModuleKind", "ModuleParams", "Parameter"]

"""The PD controller, the thesis's baseline (Sec. 4.4.1): law, config entry and registration."""

from __future__ import annotations

from typing import Any, ClassVar, Literal, Sequence

import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field

from mrrsim.control import kernels as ck
from mrrsim.control.registry import ControllerRow, register_controller
from mrrsim.control.runner import KernelLaw
from mrrsim.control.schema import ControllerConfig, per_joint
from mrrsim.control.workspace import Member, Workspace, broadcast_rows


class PD(KernelLaw):
    """u_PD = Kp·e + Kd·ė per joint (4.23); Kp in N·m/rad, Kd in N·m·s/rad, each of shape (), (J,)
    or (rows, J). Its tick is :func:`mrrsim.control.kernels.pd_tick`; after :meth:`reset`,
    :attr:`workspace` holds Kp, Kd and u_PD per batch row.

    Parameters
    ----------
    kp
        Kp, N·m/rad: shape (), (J,) or (rows, J).
    kd
        Kd, N·m·s/rad, likewise.
    """

    def __init__(self, kp: ArrayLike, kd: ArrayLike) -> None:
        self.kp = np.asarray(kp, dtype=float)
        self.kd = np.asarray(kd, dtype=float)
        self.workspace: Workspace | None = None

    def reset(self, batch: int, n_joints: int) -> None:
        rows = (n_joints,)
        values = {"kp": broadcast_rows(self.kp, batch, rows), "kd": broadcast_rows(self.kd, batch, rows)}
        self.workspace = space = Workspace(ck.PD, {**values, "u_pd": np.zeros((batch, n_joints))})
        layout = np.array([batch, n_joints, *space.offsets, *range(batch)], dtype=np.int64)
        parts = {"u_pd": space.view("u_pd")}
        self._packed([Member(np.arange(batch), ck.pd_tick, space.data, layout, parts)])


class PDController(ControllerConfig):
    """PD alone, with the tuning block's Kp and Kd."""

    type: Literal["pd"] = Field(description="the registered controller type")

    tuning_keys: ClassVar[frozenset[str]] = frozenset({"kp", "kd"})
    example: ClassVar[dict[str, Any]] = {"name": "PD", "type": "pd"}


def build_pd(rows: Sequence[ControllerRow], n_joints: int) -> PD:
    """One PD law whose row b has rows[b]'s Kp and Kd."""
    gains = [[per_joint(getattr(t, key), n_joints, cfg.tuning_key(key)) for key in ("kp", "kd")] for cfg, t in rows]
    return PD(*np.array(gains).transpose(1, 0, 2))


register_controller("pd", PDController, build_pd, stack_key=lambda row: ())

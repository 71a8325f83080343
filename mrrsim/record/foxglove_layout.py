"""A Foxglove layout for a run directory's MCAP files: the 3D robot beside per-joint plots.

Import it in Foxglove (Layouts → Import from file) after opening a run's ``.mcap``, or give it to
Lichtblick as ``layoutUrl`` (docs/guide/recording.md, "Lichtblick"). The 3D panel follows ``world`` and shows
``/scene`` (the MJCF's geoms) on the ``/tf`` chain, with the frames' axes and labels hidden (they
would cover the arm and carry its colours); per joint a column of three Plot panels: q against
q_d, e, and τ with its parts u_PD and u_Fuzzy (SI units, as recorded; a series the run lacks, such
as u_Fuzzy under PD, stays empty). Paths follow Foxglove's message-path grammar; joints are
indexed from 0 there (``/joint_state.q[0]`` is joint 1)."""

from __future__ import annotations

from typing import Any

import numpy as np

from mrrsim.record.mcap_file import SCENE_TOPIC, TF_TOPIC, TOPICS, WORLD
from mrrsim.record.rerun_file import EYE_OFFSET

#: The layout's file name in a run directory.
LAYOUT = "foxglove_layout.json"

#: The 3D panel's camera looks from the Rerun view's direction (``rerun_file.EYE_OFFSET``), FRAMING
#: times as far (Foxglove's view is narrower; chosen so that the arm spans 20–80 % of the panel's
#: width over its swing, which the Lichtblick browser test checks): DISTANCE in units of the robot's
#: extent, PHI degrees from the vertical; and THETA degrees of azimuth (Foxglove's thetaOffset).
FRAMING = 0.8
DISTANCE = FRAMING * float(np.linalg.norm(EYE_OFFSET))
PHI = float(np.degrees(np.arccos(EYE_OFFSET[2] / np.linalg.norm(EYE_OFFSET))))
THETA = 45.0

#: The parts of τ plotted beside it by default, and their names in the panel's title.
TORQUE_PARTS = ("u_pd", "u_fuzzy")
_PART_TITLES = {"u_pd": "u_PD", "u_fuzzy": "u_Fuzzy", "u_e": "u_e"}


def _plots(torque_parts: tuple[str, ...]) -> dict[str, tuple[str, list[tuple[str, str]]]]:
    """Each joint's panels: title and (group, series) per key."""
    names = ", ".join(["τ", *(_PART_TITLES.get(p, p) for p in torque_parts)])
    return {
        "q": ("q, q_d (rad)", [("joint_state", "q"), ("joint_state", "q_d")]),
        "e": ("e (rad)", [("joint_state", "e")]),
        "tau": (f"{names} (N·m)", [("control", "tau"), *(("control", p) for p in torque_parts)]),
    }


def _split(items: list[Any], direction: str) -> Any:
    """Foxglove's binary layout tree over ``items`` in equal shares."""
    if len(items) == 1:
        return items[0]
    return {
        "first": items[0],
        "second": _split(items[1:], direction),
        "direction": direction,
        "splitPercentage": 100 / len(items),
    }


def _plot(title: str, series: list[tuple[str, str]], joint: int) -> dict[str, Any]:
    return {
        "title": title,
        "paths": [
            {"value": f"{TOPICS[group]}.{name}[{joint}]", "enabled": True, "timestampMethod": "receiveTime"}
            for group, name in series
        ],
        "showLegend": True,
        "legendDisplay": "top",
        "showXAxisLabels": True,
        "showYAxisLabels": True,
        "isSynced": True,
        "xAxisVal": "timestamp",
    }


def layout(
    n_joints: int,
    look_target: np.ndarray,
    extent: float,
    torque_parts: tuple[str, ...] = TORQUE_PARTS,
    frame_ids: tuple[str, ...] = (),
) -> dict[str, Any]:
    """The layout for robots of up to ``n_joints`` joints, its camera aimed at ``look_target`` (m,
    world frame) from ``DISTANCE`` × ``extent`` (m), the parts ``torque_parts`` of /control drawn
    beside τ, the axes of ``world`` and of the link frames ``frame_ids`` hidden."""
    if n_joints < 1:
        raise ValueError(f"a layout needs at least one joint, got {n_joints}")
    panels: dict[str, dict[str, Any]] = {
        "3D!robot": {
            "followTf": WORLD,
            "followMode": "follow-pose",
            "cameraState": {
                "perspective": True,
                "distance": DISTANCE * float(extent),
                "phi": PHI,
                "thetaOffset": THETA,
                "target": [float(v) for v in look_target],
                "targetOffset": [0, 0, 0],
                "targetOrientation": [0, 0, 0, 1],
                "fovy": 45,
                "near": 0.01,
                "far": 1000,
            },
            "scene": {"transforms": {"showLabel": False}},
            "topics": {SCENE_TOPIC: {"visible": True}, TF_TOPIC: {"visible": True}},
            "transforms": {f"frame:{frame}": {"visible": False} for frame in (WORLD, *frame_ids)},
        }
    }
    columns = []
    for j in range(n_joints):
        column = []
        for key, (title, series) in _plots(torque_parts).items():
            panel = f"Plot!joint{j + 1}_{key}"
            panels[panel] = _plot(f"joint {j + 1}: {title}", series, j)
            column.append(panel)
        columns.append(_split(column, "column"))
    return {
        "configById": panels,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1},
        "layout": {"first": "3D!robot", "second": _split(columns, "row"), "direction": "row", "splitPercentage": 40},
    }

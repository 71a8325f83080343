"""A model's link frames (:class:`mrrsim.frames.LinkFrames`): which body each joint turns, the frame
each geom belongs to, and the frame each frame hangs from."""

from __future__ import annotations

import mujoco
import numpy as np

from mrrsim.frames import BASE, LinkFrames, LinkGeom
from mrrsim.robot.readout import RobotReadout


def link_frames(model: mujoco.MjModel) -> LinkFrames:
    """The link frames of a compiled robot model: a frame per joint (the body it turns, named after
    its joint module), every geom in its frame's coordinates (the world's, ``base``, for geoms on
    bodies fixed to the world), and each frame's parent.

    Parameters
    ----------
    model
        A model :func:`build` compiled.
    """
    robot = RobotReadout.from_model(model)
    bodies = np.array([model.jnt_bodyid[j.joint_id] for j in robot.joints], dtype=np.intp)
    names = tuple(j.module for j in robot.joints)
    frame_of = {int(b): n for b, n in zip(bodies, names)}
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    geoms = []
    table = robot.geoms
    for k, g in enumerate(table.ids):
        body = int(table.body_ids[k])
        while body and body not in frame_of:  # up the tree to the body a joint turns, or the world
            body = int(model.body_parentid[body])
        link = frame_of.get(body, BASE)
        frame_pos, frame_mat = (data.xpos[body], data.xmat[body].reshape(3, 3)) if body else (np.zeros(3), np.eye(3))
        rel_mat = frame_mat.T @ data.geom_xmat[g].reshape(3, 3)
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rel_mat.ravel())
        geoms.append(
            LinkGeom(
                name=table.names[k],
                link=link,
                type=int(table.types[k]),
                size=table.sizes[k].copy(),
                rgba=table.rgba[k].copy(),
                pos=frame_mat.T @ (data.geom_xpos[g] - frame_pos),
                quat=quat,
            )
        )
    parents = []
    for b in bodies:
        body = int(model.body_parentid[b])
        while body and body not in frame_of:
            body = int(model.body_parentid[body])
        parents.append(names.index(frame_of[body]) if body else -1)
    qpos_adr = np.array([j.qpos_adr for j in robot.joints], dtype=np.intp)
    return LinkFrames(names, bodies, qpos_adr, tuple(geoms), tuple(parents))

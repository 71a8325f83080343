"""Link frames, their poses at given joint angles, the geoms they carry, and quaternion rotations:
the ground floor that the robot layer (which finds a model's frames, :func:`mrrsim.robot.link_frames`)
and the record layer (which draws and streams them) both use.

A link frame is a body that a joint turns, named after its joint module (``joint1`` is the MJCF
body ``base/joint1/output`` with everything rigidly mounted on it, up to the next joint);
geoms on bodies fixed to the world belong to the frame ``base``, which is the world frame.
Poses come from the compiled model's body tree at the recorded angles, composed as
``mj_kinematics`` composes them but vectorised over a block of ticks (a test holds them to
``mj_kinematics``).
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

BASE = "base"


@dataclasses.dataclass(frozen=True)
class LinkGeom:
    """One geom for drawing, in its link's frame: MuJoCo type and size, rgba, pose (wxyz)."""

    name: str
    link: str
    type: int
    size: np.ndarray
    rgba: np.ndarray
    pos: np.ndarray
    quat: np.ndarray


@dataclasses.dataclass(frozen=True)
class LinkPoses:
    """Link frame poses at some ticks: times (T,), s; positions (T, L, 3), m; wxyz quaternions (T, L, 4)."""

    t: np.ndarray
    pos: np.ndarray
    quat: np.ndarray


@dataclasses.dataclass(frozen=True)
class LinkFrames:
    """A model's moving link frames (one per joint), the bodies they are and the geoms they carry."""

    names: tuple[str, ...]
    """Moving link frames, one per joint, in joint order."""
    bodies: np.ndarray
    qpos_adr: np.ndarray
    geoms: tuple[LinkGeom, ...]
    parents: tuple[int, ...]
    """Per link frame, the index of the frame it hangs from (the nearest moving ancestor), −1 for the world."""

    def poses(self, model: mujoco.MjModel, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World positions (T, L, 3), m, and orientations (T, L, 4) as wxyz quaternions of the
        link frames at the joint angles ``q`` (T, J), rad."""
        pos, quat = chain_kinematics(model, q, self.qpos_adr, int(self.bodies.max(initial=0)) + 1)
        return pos[:, self.bodies], quat[:, self.bodies]

    def sampled(
        self, model: mujoco.MjModel, t: np.ndarray, q: np.ndarray, ticks_before: int, decimation: int
    ) -> LinkPoses:
        """The poses of a block of a run, ticks at times ``t`` (T,), s, with angles ``q`` (T, J),
        rad, at every ``decimation``-th tick of the whole run; the block follows ``ticks_before``
        earlier ticks."""
        pick = slice((-ticks_before) % decimation, None, decimation)
        pos, quat = self.poses(model, q[pick])
        return LinkPoses(t[pick], pos, quat)

    def rest_position(self, model: mujoco.MjModel, link: int) -> np.ndarray:
        """World position of link frame ``link`` at the model's rest angles (qpos0), m."""
        pos, _ = self.poses(model, model.qpos0[self.qpos_adr][None])
        return pos[0, link]

    def relative(self, pos: np.ndarray, quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World poses (T, L, 3) and (T, L, 4) as each frame's pose in its parent frame (the world
        for a frame with no moving ancestor): p = R_parentᵀ(p − p_parent), q = q_parent* ⊗ q."""
        parents = np.asarray(self.parents, dtype=np.intp)
        moving = parents >= 0
        parent_pos = np.where(moving[:, None], pos[:, parents], 0.0)
        parent_quat = np.where(moving[:, None], quat[:, parents], np.array([1.0, 0.0, 0.0, 0.0]))
        inverse = parent_quat * np.array([1.0, -1.0, -1.0, -1.0])
        return rotate(inverse, pos - parent_pos), _qmul(inverse, quat)


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of wxyz quaternions, broadcast over leading axes."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def rotate(quat: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate vectors v (…, 3) by unit wxyz quaternions (…, 4): v + 2w(u×v) + 2u×(u×v)."""
    w, x, y, z = np.moveaxis(quat, -1, 0)
    vx, vy, vz = np.moveaxis(np.broadcast_to(v, quat.shape[:-1] + (3,)), -1, 0)
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return np.stack([vx + w * tx + y * tz - z * ty, vy + w * ty + z * tx - x * tz, vz + w * tz + x * ty - y * tx], -1)


def chain_kinematics(
    model: mujoco.MjModel, q: np.ndarray, qpos_adr: np.ndarray, n_bodies: int
) -> tuple[np.ndarray, np.ndarray]:
    """World poses of bodies 0 … n_bodies−1 at T joint configurations, vectorised over T.

    The same composition as ``mj_kinematics`` (body offset from the parent, then each hinge's
    rotation about its axis through its anchor by q − qpos0, each slide's translation), written
    over arrays so that a block of ticks costs a few numpy calls per body rather than one MuJoCo
    call per tick. ``q`` (T, J) holds the values at ``qpos_adr``; other joints stay at qpos0.
    Only hinge and slide joints are supported. Returns positions (T, n_bodies, 3) and wxyz
    quaternions (T, n_bodies, 4).
    """
    qpos = np.broadcast_to(model.qpos0, (len(q), model.nq)).copy()
    qpos[:, qpos_adr] = q
    pos = np.zeros((len(q), n_bodies, 3))
    quat = np.zeros((len(q), n_bodies, 4))
    quat[:, 0, 0] = 1.0
    for b in range(1, n_bodies):
        parent = model.body_parentid[b]
        p = pos[:, parent] + rotate(quat[:, parent], model.body_pos[b])
        r = _qmul(quat[:, parent], model.body_quat[b])
        for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]):
            kind, adr, axis = model.jnt_type[j], model.jnt_qposadr[j], model.jnt_axis[j]
            value = (qpos[:, adr] - model.qpos0[adr])[:, None]
            if kind == mujoco.mjtJoint.mjJNT_HINGE:
                anchor = p + rotate(r, model.jnt_pos[j])
                r = _qmul(r, np.concatenate([np.cos(value / 2), np.sin(value / 2) * axis], axis=-1))
                p = anchor - rotate(r, model.jnt_pos[j])
            elif kind == mujoco.mjtJoint.mjJNT_SLIDE:
                p = p + rotate(r, axis) * value
            else:
                raise ValueError(f"link poses support hinge and slide joints, not joint {j} of type {kind}")
        pos[:, b], quat[:, b] = p, r / np.linalg.norm(r, axis=-1, keepdims=True)
    return pos, quat

"""Regenerate the standard robot models in models/ from configs/robots/*.yaml.

    python scripts/build_models.py

Writes models/mrr_<configuration>.xml and models/mrr_<configuration>_scene.xml for each
standard module configuration, and models/arm2.urdf: the parallel configuration as a URDF (the
example robot file, configs/robots/arm2.yaml; its drives are in that YAML, since a URDF has no
actuators). tests/robot/ fails if the committed files differ from what this produces.
"""

from __future__ import annotations

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from mrrsim.config.robot import STANDARD_ROBOTS, standard_robot
from mrrsim.resources import models_dir
from mrrsim.robot import RobotReadout, build, write_model

URDF_EXAMPLE = "arm2.urdf"
#: The URDF's names for the parallel robot's joints, and for its payload link.
URDF_JOINTS = {"joint1": "shoulder", "joint2": "elbow"}


def _num(value: float) -> str:
    return repr(float(value))


def _nums(values) -> str:
    return " ".join(_num(v) for v in values)


def _link(name: str) -> str:
    parts = [p for p in name.split("/") if p]
    return "_".join(parts[-2:]) if len(parts) > 1 else parts[0]


def _origin(pos, quat) -> str:
    rpy = Rotation.from_quat(np.roll(quat, -1)).as_euler("xyz")  # URDF rpy: fixed axes x, y, z
    return f'<origin xyz="{_nums(pos)}" rpy="{_nums(rpy)}"/>'


def _geometry(model: mujoco.MjModel, g: int) -> str:
    size, kind = model.geom_size[g], model.geom_type[g]
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return f'<box size="{_nums(2 * size)}"/>'
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return f'<cylinder radius="{_num(size[0])}" length="{_num(2 * size[1])}"/>'
    assert kind == mujoco.mjtGeom.mjGEOM_SPHERE, f"geom type {kind} has no URDF shape"
    return f'<sphere radius="{_num(size[0])}"/>'


def to_urdf(model: mujoco.MjModel, name: str) -> str:
    """A compiled module robot as URDF: a link per body (its inertial and its geoms as visuals), a
    revolute joint for each hinge (with its range, torque limit, damping and friction), fixed
    joints elsewhere. Drives stay out (URDF has no actuators)."""
    labels = {j.joint_id: URDF_JOINTS[j.module] for j in RobotReadout.from_model(model).joints}
    lines = [f'<robot name="{name}">']
    for b in range(1, model.nbody):
        lines.append(f'  <link name="{_link(model.body(b).name)}">')
        if model.body_mass[b] > 0:
            ixx, iyy, izz = model.body_inertia[b]
            lines += [
                "    <inertial>",
                f"      {_origin(model.body_ipos[b], model.body_iquat[b])}",
                f'      <mass value="{_num(model.body_mass[b])}"/>',
                f'      <inertia ixx="{_num(ixx)}" iyy="{_num(iyy)}" izz="{_num(izz)}" ixy="0" ixz="0" iyz="0"/>',
                "    </inertial>",
            ]
        for g in np.flatnonzero(model.geom_bodyid == b):
            rgba = " ".join(f"{v:.6g}" for v in model.geom_rgba[g])
            lines += [
                f'    <visual name="{_link(model.geom(g).name)}">',
                f"      {_origin(model.geom_pos[g], model.geom_quat[g])}",
                f"      <geometry>{_geometry(model, g)}</geometry>",
                f'      <material name="{_link(model.body(b).name)}_{g}"><color rgba="{rgba}"/></material>',
                "    </visual>",
            ]
        lines.append("  </link>")
    for b in range(2, model.nbody):
        parent, child = _link(model.body(int(model.body_parentid[b])).name), _link(model.body(b).name)
        joints = np.flatnonzero(model.jnt_bodyid == b)
        head = f'  <joint name="{child}_fixed" type="fixed">'
        body = [f'    <parent link="{parent}"/>', f'    <child link="{child}"/>']
        body.append(f"    {_origin(model.body_pos[b], model.body_quat[b])}")
        if len(joints):
            (j,) = joints
            dof = model.jnt_dofadr[j]
            head = f'  <joint name="{labels[j]}" type="revolute">'
            lo, hi = model.jnt_range[j]
            body += [
                f'    <axis xyz="{_nums(model.jnt_axis[j])}"/>',
                f'    <limit lower="{_num(lo)}" upper="{_num(hi)}" effort="{_num(model.jnt_actfrcrange[j, 1])}" velocity="10"/>',
                f'    <dynamics damping="{_num(model.dof_damping[dof])}" friction="{_num(model.dof_frictionloss[dof])}"/>',
            ]
        lines += [head, *body, "  </joint>"]
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def main() -> None:
    for name in STANDARD_ROBOTS:
        for path in write_model(standard_robot(name), models_dir()):
            print(f"wrote {path}")
    path = models_dir() / URDF_EXAMPLE
    path.write_text(to_urdf(build(standard_robot("parallel"))[0], "arm2"))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()

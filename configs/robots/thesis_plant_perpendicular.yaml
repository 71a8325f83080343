# The perpendicular robot with the plant of thesis_plant: the accepted plant nearest the centre of
# the set (variant per-sample, box 2 trial 46), rounded to 4 significant digits; PD MSE / target
# before rounding: parallel j1 0.916, parallel j2 0.930, perpendicular j1 0.967, perpendicular j2
# 0.937.
# Configuration 2 of Sec. 4.4 (Fig. 4.9): joint 1 vertical, joint 2 horizontal, so gravity
# loads joint 2 (consistent with its larger errors in Table 4.4). Joint 2 is mounted on the
# end of link 1 turned -90° about the link's axis: its axis then points along +y at q1 = 0,
# and link 2 swings in the vertical x-z plane.
name: perpendicular
modules:
  - {name: base, module: base}
  - {name: joint1, module: joint}
  - {name: link1, module: link}
  - {name: joint2, module: joint, mount: {euler_deg: [-90, 0, 0]}}
  - {name: link2, module: link}
  - {name: payload, module: payload}
joints:
  joint1:
    armature: 0.01436
    damping: 3.97
    friction: 32.65
  joint2:
    armature: 0.4953
    damping: 12.34
    friction: 13.46

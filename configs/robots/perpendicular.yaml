# Configuration 2 of Sec. 4.4 (Fig. 4.9): joint 1 vertical, joint 2 horizontal, so gravity
# loads joint 2 (consistent with its larger errors in Table 4.4). Joint 2 is mounted on the
# end of link 1 turned -90° about the link's axis: its axis then points along +y at q1 = 0,
# and link 2 swings in the vertical x-z plane.
name: mrr_perpendicular
modules:
  - {name: base, module: base}
  - {name: joint1, module: joint}
  - {name: link1, module: link}
  - {name: joint2, module: joint, mount: {euler_deg: [-90, 0, 0]}}
  - {name: link2, module: link}
  - {name: payload, module: payload}

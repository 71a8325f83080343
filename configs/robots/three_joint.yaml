# A third robot from the same modules, with no code change: three joints, the last one
# horizontal (a shoulder-elbow-wrist arm), a longer first link, a stiffer gear on joint 1,
# and a 2 kg payload.
name: mrr_three_joint
modules:
  - {name: base, module: base}
  - {name: joint1, module: joint, params: {gear_ratio: 160}}
  - {name: link1, module: link, params: {length: 0.45, mass: 1.3}}
  - {name: joint2, module: joint}
  - {name: link2, module: link}
  - {name: joint3, module: joint, mount: {euler_deg: [-90, 0, 0]}}
  - {name: link3, module: link, params: {length: 0.2, mass: 0.6}}
  - {name: payload, module: payload, params: {mass: 2.0}}

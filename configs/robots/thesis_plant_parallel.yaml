# The parallel robot with the plant of thesis_plant: the accepted plant nearest the centre of the set (variant per-sample, box 2 trial 46); PD MSE / target: parallel j1 0.916, parallel j2 0.930, perpendicular j1 0.967, perpendicular j2 0.937.
# Configuration 1 of Sec. 4.4 (Fig. 4.4): both joint axes parallel and vertical, so the arm
# moves in a horizontal plane and gravity loads neither joint. Payload 6.8 kg at the end of
# the second arm. Module values are the defaults of models/modules/*.xml (models/README.md).
name: thesis_plant_parallel
modules:
  - {name: base, module: base}
  - {name: joint1, module: joint}
  - {name: link1, module: link}
  - {name: joint2, module: joint}
  - {name: link2, module: link}
  - {name: payload, module: payload}
joints:
  joint1:
    friction: 32.64633174019221
    damping: 3.9698122056285916
    armature: 0.014359856749101412
  joint2:
    friction: 13.456485423966974
    damping: 12.335280676160208
    armature: 0.49530805937636496

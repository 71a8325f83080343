# The parallel robot with the plant of thesis_plant: the accepted plant nearest the centre of the
# set (variant per-sample, box 2 trial 46), rounded to 4 significant digits; PD MSE / target before
# rounding: parallel j1 0.916, parallel j2 0.930, perpendicular j1 0.967, perpendicular j2 0.937.
# Configuration 1 of Sec. 4.4 (Fig. 4.4): both joint axes parallel and vertical, so the arm
# moves in a horizontal plane and gravity loads neither joint. Payload 6.8 kg at the end of
# the second arm. Module values are the defaults of models/modules/*.xml (models/README.md).
name: parallel
modules:
  - {name: base, module: base}
  - {name: joint1, module: joint}
  - {name: link1, module: link}
  - {name: joint2, module: joint}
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

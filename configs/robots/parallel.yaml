# Configuration 1 of Sec. 4.4 (Fig. 4.4): both joint axes parallel and vertical, so the arm
# moves in a horizontal plane and gravity loads neither joint. Payload 6.8 kg at the end of
# the second arm. Module values are the defaults of models/modules/*.xml (models/README.md).
name: mrr_parallel
modules:
  - {name: base, module: base}
  - {name: joint1, module: joint}
  - {name: link1, module: link}
  - {name: joint2, module: joint}
  - {name: link2, module: link}
  - {name: payload, module: payload}

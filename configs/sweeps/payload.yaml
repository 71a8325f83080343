# Sweep (b): payload mass 0-10 kg on both configurations x the five controllers of Tables
# 4.3-4.4, the hand-tuned paper suite (the invented robot) otherwise unchanged (60 s, tuning for
# 6.8 kg). The thesis tested 6.8 kg only; this is its claim that the varying-parameter controller
# copes with changing, unknown dynamics, checked across the load.
name: payload
base: ../paper_handtuned.yaml
axes:
  - {key: robots.*.modules.payload.params.mass, label: payload_kg, linspace: {start: 0.0, stop: 10.0, num: 11}}
plots:
  - {kind: line, x: payload_kg}
  - {kind: line, x: payload_kg, metric: pim_percent}

# Sec. 3.5, Example 1, case study a: the SISO IT2 TSK A2-C0 loop of Sec. 3.3.
#
# Rules (3.128)-(3.130) and m = n = 0.1, the thesis's Table 3.1 tunings with its P, and its
# bounds m' in [0.176, 0.5], n' in [0.149, 1.299] as the grid over which the thesis's LMIs
# (3.85)-(3.87) and the vertex certificate of the loop itself are compared.
#
# Fig. 3.2's MFs are not in the text. Chosen: IT2 Gaussians with uncertain width centred on
# the ends of the state box [-3, 1], F1 (C1) on -3 and F2 (C2) on 1, so that rule 1 ("x(k) is
# F1 and x(k-1) is F2") dominates when the state falls and rule 2 when it rises; widths
# [1.5, 2.0] for the plant and [1.2, 1.8] for the controller keep both rules firing over the box.
kind: siso
name: case_a
title: "Example 1, case study a: SISO IT2 TSK A2-C0 loop"
a: [[2.3, -2.0], [1.5, -1.0]]
b: [0.7, 0.01]
c: [[-0.9, -1.08], [1.4, -2.1]]
m: 0.1
n: 0.1
plant_sets:
  - [{mean: -3.0, sigma_lower: 1.5, sigma_upper: 2.0}, {mean: 1.0, sigma_lower: 1.5, sigma_upper: 2.0}]
  - [{mean: 1.0, sigma_lower: 1.5, sigma_upper: 2.0}, {mean: -3.0, sigma_lower: 1.5, sigma_upper: 2.0}]
controller_sets:
  - [{mean: -3.0, sigma_lower: 1.2, sigma_upper: 1.8}, {mean: 1.0, sigma_lower: 1.2, sigma_upper: 1.8}]
  - [{mean: 1.0, sigma_lower: 1.2, sigma_upper: 1.8}, {mean: -3.0, sigma_lower: 1.2, sigma_upper: 1.8}]
state_box: [-3.0, 1.0]
tuning:
  - {mp: 0.2, np: 0.2, thesis_P: [[24.691, -23.500], [-23.500, 44.044]]}
  - {mp: 0.32, np: 0.32, thesis_P: [[21.279, -20.197], [-20.197, 37.998]]}
  - {mp: 0.45, np: 0.38, thesis_P: [[16.645, -15.745], [-15.745, 29.746]]}
grid: {mp: [0.176, 0.5], np: [0.149, 1.299], points: 12}
thesis_bounds: [[0.176, 0.5], [0.149, 1.299]]
history: [0.1, 0.01]
steps: 28
seed: 0

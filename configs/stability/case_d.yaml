# Sec. 3.5, Example 2, case study d: Chua's circuit (3.145)-(3.148) under T1 and IT2 TS
# controllers (b = I, F from [144]), switched on at 30 s, from x(0) = [1, 0, 0].
# Fig. 3.13's sets are not in the text, and the printed R and C2 disagree with (3.149): see
# mrrsim/stability/chua_case.py for both choices (R = 0.7, C2 = 2, from the model).
kind: chua
name: case_d
title: "Example 2, case study d: Chua's circuit, IT2 TS controller"
A:
  - [[5.7143, 14.2857, 0.0], [0.7143, -0.7143, 0.5], [0.0, -7.0, 0.0]]
  - [[-12.0190, 14.2857, 0.0], [0.7143, -0.7143, 0.5], [0.0, -7.0, 0.0]]
b:
  - [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
  - [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
F:
  - [[-33.3333, -31.6202, -1.7961], [24.2702, 0.0167, -1.9808], [1.7961, 8.4808, -0.3333]]
  - [[3.0667, 21.4379, -3.7158], [-28.7879, 0.0167, -20.2722], [3.7158, 26.7722, -0.3333]]
mp: 0.8
np: 0.8
thesis_P: [[2.2240, 0.0112, 0.1701], [0.0112, 2.5747, -0.0198], [0.1701, -0.0198, 2.0743]]
spread: 0.2
initial: [1.0, 0.0, 0.0]
duration: 50.0
control_on: 30.0
thesis_transients: {IT2: [0.15, 0.19], T1: [0.22, 0.25]}
seed: 0

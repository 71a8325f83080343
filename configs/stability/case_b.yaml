# Sec. 3.5, Example 1, case study b: the inverted pendulum (3.131)-(3.133) under an IT2 TS
# controller, with Tanaka and Wang's T1 TS model (3.134)-(3.135) and gains (3.136).
#
# (3.136) prints f2 = [2551.6, 0.7640]. The text says the gains place the poles by pole
# placement, at e1 = e2 = -2 like f1's: A2 + b2 f2 has poles near -2 only with f2 = [2551.6,
# 764.0] (with 0.7640 they sit at -0.002 +- 1.98j), and only then does the thesis's P (3.138)
# satisfy (3.137). We take 764.0.
#
# Fig. 3.5's MFs are not in the text: triangles "about 0" and their complements "about +-pi/2",
# widened and narrowed by `spread` for the IT2 controller (mrrsim/stability/pendulum.py).
kind: pendulum
name: case_b
title: "Example 1, case study b: inverted pendulum, IT2 TS controller"
A: [[[0.0, 1.0], [17.3118, 0.0]], [[0.0, 1.0], [9.3696, 0.0]]]
b: [[0.0, -0.1765], [0.0, -0.0052]]
F: [[120.6667, 22.6667], [2551.6, 764.0]]
mp: 1.0
np: 0.9
thesis_P: [[0.6219, 0.0852], [0.0852, 0.0324]]
spread: 0.2
initial_angles: [0.105, 0.873, 1.483]
duration: 6.0
thesis_table:
  - {controller: linear, times: [[1.72, 3.42], null, null]}
  - {controller: T1, times: [[0.64, 1.16], [0.63, 1.53], [0.65, 1.75]]}
  - {controller: nonlinear, times: [[1.72, 3.42], [1.83, 3.47], [2.44, 3.47]]}
  - {controller: IT2, times: [[0.49, 0.90], [0.62, 1.45], [0.63, 1.64]]}
seed: 0

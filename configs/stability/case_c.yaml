# Sec. 3.5, Example 2, case study c: the model car of [141] under T1 and IT2 TS controllers.
#
# (3.140) prints b1 = b2 = [0.357143, 1]. The thesis's own H_t (3.142) and its check (3.144)
# follow from b = [0.357143, 0] (the car's heading changes with the steering, x1 = position
# does not, directly: vt/L = 1/2.8 = 0.357143), so the config takes 0 for the second entry;
# the report compares our H_t with the printed ones. The H_t are computed for m' + n' = 1;
# m' and n' themselves are not printed: m' = n' = 0.5. The thesis lists H1..H5 in the order
# below, not in (3.114)'s; its H5 = G222 has the second row [1, 1] in print, but its check
# (3.144) of H5 follows from A2's second row [0.003183, 1], which the report shows.
kind: car
name: case_c
title: "Example 2, case study c: model car, IT2 TS controller"
A: [[[1.0, 0.0], [1.0, 1.0]], [[1.0, 0.0], [0.003183, 1.0]]]
b: [[[0.357143], [0.0]], [[0.357143], [0.0]]]
F: [[[-0.4212, -0.02933]], [[-0.0991, -0.00967]]]
mp: 0.5
np: 0.5
thesis_P: [[699.6386, 57.3766], [57.3766, 11.7997]]
thesis_H:
  "G111": [[0.8495, -0.0105], [1.0, 1.0]]
  "(G112+G121)/2": [[0.9071, -0.0070], [1.0, 1.0]]
  "(G122+G211)/2": [[0.9071, -0.0070], [0.5016, 1.0]]
  "(G212+G221)/2": [[0.9071, -0.0070], [0.0032, 1.0]]
  "G222": [[0.9646, -0.0035], [1.0, 1.0]]
spread: 0.2
state_box: [[-3.141592653589793, 3.141592653589793], [-25.0, 25.0]]
thesis_bounds: [[-6.207, 1.275], [-2.235, 4.935]]
initial: [3.141592653589793, 20.0]
duration: 150
steering_limit: 1.0471975511965976
seed: 0

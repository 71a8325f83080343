# Sec. 5.5, Example 1, Part B: f(x) = x^2 ln(x) from 75 random points, five Gaussian sets
# (Table 5.3), m = 0.007 and n = 0.29. The thesis says the points lie in [1, 2], but its sets'
# means run from 1.027 to 2.984, and on [1, 3] its own sets give R_T1 = 0.1098, exactly the
# printed value, and e_T1 = 0.052 (printed 0.053), where [1, 2] gives R_T1 = 0.2135: the domain is
# [1, 3], and "[1, 2]" a misprint (docs/thesis-errata.md).
# As in Part A, its consequents are fitted by (5.44), the data are drawn with seed 0, and
# alpha = beta = 1.
name: example_1b
title: "Example 1, Part B: f(x) = x^2 ln(x)"
function: "x^2 ln(x)"
domain: [[1.0, 3.0]]
points: 75
sets: 5
dy_des: [0.01, 0.05, 0.1, 0.15, 0.2]
alpha: 1.0
beta: 1.0
iterations: 30
seed: 0
# Table 5.5 repeats the example with 100 points on the thesis's own random draw; its values count
# as reproduced where they fall within our 95 % range over 20 draws.
resample: {points: 100, seeds: 20, table: "5.5"}
published:
  m: 0.007
  n: 0.29
  inputs:
    - mean: [1.0270, 1.5160, 2.0100, 2.4990, 2.9840]
      sigma: [0.2340, 0.2555, 0.2655, 0.2657, 0.2417]
      sigma_lower: [0.2059, 0.2248, 0.2336, 0.2338, 0.2127]
      sigma_upper: [0.2363, 0.2581, 0.2682, 0.2684, 0.2241]
thesis:
  table: "5.4"
  e_t1: [0.0531, 0.0534, 0.0542, 0.0556, 0.0576]
  e_it2: [0.0481, 0.0485, 0.0497, 0.0517, 0.0546]
  r_t1: [[0.1098]]
  r_it2: [[0.1109]]

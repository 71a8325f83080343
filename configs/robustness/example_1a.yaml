# Sec. 5.5, Example 1, Part A: f(x) = x + 1/x^2 from 75 random points in [1, 3], four Gaussian
# sets. The thesis prints its sets (Table 5.1) and m, n, but not its consequents, data, or the
# bounds alpha, beta: the consequents of its sets are fitted here by (5.44), the data are drawn
# with seed 0, and alpha = beta = 1.
name: example_1a
title: "Example 1, Part A: f(x) = x + 1/x^2"
function: "x + 1/x^2"
domain: [[1.0, 3.0]]
points: 75
sets: 4
dy_des: [0.01, 0.05, 0.1, 0.15, 0.2]
alpha: 1.0
beta: 1.0
iterations: 30
seed: 0
published:
  m: 0.88
  n: 1.1
  inputs:
    - mean: [0.8375, 1.4490, 2.1370, 2.7950]
      sigma: [0.1111, 0.1876, 0.1231, 0.1196]
      sigma_lower: [0.0978, 0.1651, 0.1083, 0.1052]
      sigma_upper: [0.1222, 0.2064, 0.1354, 0.1316]
thesis:
  table: "5.2"
  e_t1: [0.3617, 0.3596, 0.3587, 0.3506, 0.3302]
  e_it2: [0.0940, 0.1014, 0.0942, 0.0839, 0.0837]
  r_t1: [[0.5073]]
  r_it2: [[0.5915]]

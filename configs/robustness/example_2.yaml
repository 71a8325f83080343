# Sec. 5.5, Example 2: f(x1, x2) = sin(x1)/x1 * sin(x2)/x2 on [-10, 10]^2, 100 random points,
# four Gaussian sets per input (16 rules), m = 0.3 and n = 0.1 (Table 5.6). Table 5.6 prints
# the second input's MF2 upper width as "sigma" (taken as sigma_u). As in Example 1, the
# thesis's consequents are fitted by (5.44), the data drawn with seed 0, alpha = beta = 1; the
# IT2 design search is kept short (5 generations of population 5) to keep the run near 10 s.
name: example_2
title: "Example 2: f(x1, x2) = sin(x1)/x1 * sin(x2)/x2"
function: "sin(x1)/x1 * sin(x2)/x2"
domain: [[-10.0, 10.0], [-10.0, 10.0]]
points: 100
sets: 4
dy_des: [0.01, 0.03, 0.05, 0.07, 0.1]
alpha: 1.0
beta: 1.0
iterations: 5
population: 5
seed: 0
published:
  m: 0.3
  n: 0.1
  inputs:
    - mean: [-9.7910, -3.9740, 1.1110, 8.0220]
      sigma: [2.9290, 1.7180, 2.2510, 3.7520]
      sigma_lower: [2.6361, 1.5462, 2.0259, 3.3768]
      sigma_upper: [2.9290, 1.7180, 2.2510, 3.7520]
    - mean: [-9.3970, -3.2000, 2.8460, 9.2040]
      sigma: [3.0390, 2.7360, 2.8220, 3.4400]
      sigma_lower: [2.7351, 2.4624, 2.5398, 3.0960]
      sigma_upper: [3.0390, 2.7360, 2.8220, 3.4400]
thesis:
  table: "5.7"
  e_t1: [0.1491, 0.1491, 0.1499, 0.1615, 0.1763]
  e_it2: [0.1476, 0.1449, 0.1450, 0.1534, 0.1688]
  r_t1: [[0.0114, 0.0100], [0.0034, 0.0033], [0.0066, 0.9400], [0.0021, 2.8471], [1, 3]]
  r_it2: [[0.0166, 0.0100], [0.0034, 0.0034], [0.0081, 0.5120], [0.0067, 2.6029], [1, 3]]

# Sec. 5.5, Example 3: f(x, y, z) = (1 + x^-0.5 + y^-1 + z^-1.5)^2 on [1, 6]^3, four Gaussian
# sets per input (64 rules), m = n = 0.1 (Tables 5.8-5.9). The thesis does not give the sample
# size: 500 points (64 rules x 4 consequents = 256 unknowns need more than 100), seed 0,
# alpha = beta = 1; the T1 fit is capped at 40 LM evaluations and the IT2 search at 6
# generations of population 5 to keep the run under a minute.
# Table 5.9 (third input) is garbled for MF1 and MF2: its T1 widths 0.9375 and 2.635 break the
# sigma_l = 0.9 sigma, sigma_u = 1.3 sigma that every other set of Tables 5.8-5.9 keeps, so the
# T1 widths there are taken as sigma_u / 1.3 (0.5435, 0.5925, which sigma_l / 0.9 confirms);
# the means are as printed (4.299, 1.539, 4.27, 5.935, unordered). Table 5.8's "0.0.6994" is
# read as 0.6994 (= 0.9092 / 1.3).
name: example_3
title: "Example 3: f(x, y, z) = (1 + x^-0.5 + y^-1 + z^-1.5)^2"
function: "(1 + x^-0.5 + y^-1 + z^-1.5)^2"
domain: [[1.0, 6.0], [1.0, 6.0], [1.0, 6.0]]
points: 500
sets: 4
dy_des: [0.01, 0.03, 0.05, 0.07, 0.1]
alpha: 1.0
beta: 1.0
fit_iterations: 40
iterations: 6
population: 5
seed: 0
published:
  m: 0.1
  n: 0.1
  inputs:
    - mean: [1.125, 2.796, 4.346, 5.968]
      sigma: [0.6754, 0.6192, 0.5991, 0.6619]
      sigma_lower: [0.6079, 0.5573, 0.5392, 0.5957]
      sigma_upper: [0.8780, 0.8050, 0.7788, 0.8605]
    - mean: [1.063, 2.701, 4.299, 5.91]
      sigma: [0.6994, 0.6424, 0.6647, 0.6463]
      sigma_lower: [0.6295, 0.5782, 0.5982, 0.5817]
      sigma_upper: [0.9092, 0.8351, 0.8641, 0.8402]
    - mean: [4.299, 1.539, 4.27, 5.935]
      sigma: [0.5435, 0.5925, 0.7054, 0.6386]
      sigma_lower: [0.4891, 0.5333, 0.6349, 0.5747]
      sigma_upper: [0.7066, 0.7703, 0.9170, 0.8302]
thesis:
  table: "5.10"
  e_t1: [0.0015, 0.0123, 0.0325, 0.0621, 0.1222]
  e_it2: [0.0012, 0.0108, 0.0285, 0.0533, 0.1040]
  r_t1: [[0.0100, 0.2600, 0.0100], [0.0027, 0.2533, 0.0025], [8.9848e-4, 0.2480, 0.0011], [0.0014, 0.2471, 0.0010], [0.0020, 0.2440, 0.0016]]
  r_it2: [[0.0105, 0.2600, 0.0125], [0.0029, 0.2600, 0.0028], [0.0014, 0.2560, 0.0014], [0.0025, 0.2514, 0.0013], [0.0027, 0.2470, 0.0051]]

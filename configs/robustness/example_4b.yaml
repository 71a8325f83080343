# Sec. 5.5, Example 4, Part B: y(k+1) = 0.4 y(k) + f(u(k)) (5.55), y(0) = 0.01, with the unknown
# f(u) = u/(1 + u^2) (our reading of (5.56)'s "u/(1 + u3)", whose cube would put a pole at
# u = -1 inside the range of Table 5.14's sets), identified from 75 points by four Gaussian sets
# (Table 5.14, m = 0.3, n = 0.1). The points are drawn from [-1, 1] (Table 5.14's means span
# -0.975 ... 0.963); the simulation runs k = 0 ... 100 on u(k) = sin(2 pi k / 25). Seed 0,
# alpha = beta = 1.
name: example_4b
title: "Example 4, Part B: y(k+1) = 0.4 y(k) + u/(1 + u^2)"
plant: "0.4 y(k) + f(u(k))"
steps: 101
y0: 0.01
inputs:
  - {offset: 0.0, amplitude: 1.0, period: 25}
deviations: [0.05, 0.1, 0.15]
functions:
  - name: f
    function: "u/(1+u^2)"
    domain: [[-1.0, 1.0]]
    points: 75
    sets: 4
    dy_des: [0.05, 0.1, 0.15]
    iterations: 20
    population: 5
    published:
      m: 0.3
      n: 0.1
      inputs:
        - mean: [-0.9754, -0.3357, 0.3566, 0.9632]
          sigma: [0.3573, 0.3797, 0.3908, 0.3774]
          sigma_lower: [0.3287, 0.3493, 0.3595, 0.3472]
          sigma_upper: [0.3716, 0.3949, 0.4064, 0.3925]
    thesis:
      table: "5.15"
      e_t1: [0.0185, 0.0220, 0.0278]
      e_it2: [0.0145, 0.0184, 0.0231]
      r_t1: [[0.2945]]
      r_it2: [[0.2921]]
thesis:
  table: "5.16"
  e_t1: [0.0029, 0.0039, 0.0055]
  e_it2: [0.0026, 0.0035, 0.0046]

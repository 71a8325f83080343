# Sec. 5.5, Example 4, Part A: y(k+1) = 0.3 y(k) + 0.6 y(k-1) + f(u(k)) (5.53) with the unknown
# f(u) = sin(u) cos(u) (5.54), identified from 50 points by three Gaussian sets (Table 5.11,
# m = 0.2, n = 0.01). The thesis does not say where u lies or what drives the simulation: the
# points are drawn from [0.5, 2] (Table 5.11's means span 0.55 ... 1.93), the simulation runs
# k = 0 ... 250 on u(k) = 1.25 + 0.75 sin(2 pi k / 50), from rest. Seed 0, alpha = beta = 1.
name: example_4a
title: "Example 4, Part A: y(k+1) = 0.3 y(k) + 0.6 y(k-1) + sin(u) cos(u)"
plant: "0.3 y(k) + 0.6 y(k-1) + f(u(k))"
steps: 251
y0: 0.0
inputs:
  - {offset: 1.25, amplitude: 0.75, period: 50}
deviations: [0.01, 0.05, 0.1]
functions:
  - name: f
    function: "sin(u) cos(u)"
    domain: [[0.5, 2.0]]
    points: 50
    sets: 3
    dy_des: [0.01, 0.05, 0.07, 0.1]
    iterations: 20
    population: 5
    published:
      m: 0.2
      n: 0.01
      inputs:
        - mean: [0.5511, 1.2800, 1.9280]
          sigma: [0.3172, 0.3660, 0.3592]
          sigma_lower: [0.2633, 0.3038, 0.2981]
          sigma_upper: [0.4758, 0.5490, 0.5388]
    thesis:
      table: "5.12"
      e_t1: [0.0032, 0.0138, 0.0181, 0.0234]
      e_it2: [0.0004, 0.0032, 0.0042, 0.0055]
      r_t1: [[0.9984]]
      r_it2: [[1.0016]]
thesis:
  table: "5.13"
  e_t1: [0.0037, 0.0135, 0.0368]
  e_it2: [0.0012, 0.0047, 0.0138]

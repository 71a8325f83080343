# Sec. 5.5, Example 5: y(k+1) = f(u1(k)) + g(u2(k)) + 0.2 y(k) (5.57) with the unknown
# f = 1/(1 + u1^2) and g = exp(-u2^2), each identified from 100 points by six Gaussian sets
# (Tables 5.17-5.18; m_f = 0.023, n_f = 0.41, m_g = 0.001, n_g = 0.5). The points are drawn from
# [0, 2] for u1 and [0, 1] for u2 (the tables' means span 0.05 ... 1.99 and 0.03 ... 0.99); the
# thesis gives neither the simulation's length nor its inputs: k = 0 ... 100 on
# u1(k) = 1 + sin(2 pi k / 25), u2(k) = 0.5 + 0.5 sin(2 pi k / 10), from rest. Seeds 0 and 1,
# alpha = beta = 1.
name: example_5
title: "Example 5: y(k+1) = 1/(1 + u1^2) + exp(-u2^2) + 0.2 y(k)"
plant: "0.2 y(k) + f(u1(k)) + g(u2(k))"
steps: 101
y0: 0.0
inputs:
  - {offset: 1.0, amplitude: 1.0, period: 25}
  - {offset: 0.5, amplitude: 0.5, period: 10}
deviations: [0.01, 0.1, 0.15]
functions:
  - name: f
    title: "Example 5, f(u1) = 1/(1 + u1^2)"
    function: "1/(1+u^2)"
    domain: [[0.0, 2.0]]
    points: 100
    sets: 6
    dy_des: [0.05, 0.1, 0.15]
    iterations: 20
    population: 5
    seed: 0
    published:
      m: 0.023
      n: 0.41
      inputs:
        - mean: [0.0475, 0.4030, 0.8036, 1.1980, 1.5920, 1.9870]
          sigma: [0.2533, 0.2666, 0.2665, 0.2483, 0.2248, 0.1953]
          sigma_lower: [0.2280, 0.2399, 0.2399, 0.2235, 0.2023, 0.1758]
          sigma_upper: [0.3293, 0.3466, 0.3465, 0.3228, 0.2922, 0.2539]
    thesis:
      table: "5.19"
      e_t1: [0.0012, 0.0033, 0.0073]
      e_it2: [1.7380e-4, 6.4067e-4, 0.0016]
      r_t1: [[1.5382]]
      r_it2: [[1.5396]]
  - name: g
    title: "Example 5, g(u2) = exp(-u2^2)"
    function: "exp(-u^2)"
    domain: [[0.0, 1.0]]
    points: 100
    sets: 6
    dy_des: [0.05, 0.1, 0.15]
    iterations: 20
    population: 5
    seed: 1
    published:
      m: 0.001
      n: 0.5
      inputs:
        - mean: [0.0318, 0.2252, 0.4130, 0.6070, 0.7935, 0.9922]
          sigma: [0.1041, 0.1222, 0.1325, 0.1303, 0.1137, 0.0946]
          sigma_lower: [0.0989, 0.1161, 0.1259, 0.1238, 0.1080, 0.0899]
          sigma_upper: [0.1457, 0.1711, 0.1855, 0.1824, 0.1592, 0.1324]
    thesis:
      table: "5.20"
      e_t1: [0.0015, 0.0057, 0.0201]
      e_it2: [5.3622e-4, 0.0028, 0.0088]
      r_t1: [[1.1573]]
      r_it2: [[1.1655]]
thesis:
  table: "5.21"
  e_t1: [0.5297, 0.6896, 0.8007]
  e_it2: [0.3236, 0.6210, 0.5576]

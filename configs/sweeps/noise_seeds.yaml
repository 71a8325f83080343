# Sweep (c): the paper suite under encoder noise (0.01 deg standard deviation, about 11 counts of
# the 409600-count encoder) for 20 seeds: confidence intervals on the ordering of Tables 4.3 and
# 4.4 (summary.md), and the MSE distributions per controller.
name: noise_seeds
base: ../paper.yaml
set:
  sensor.noise_std_deg: 0.01
axes:
  - {key: seed, values: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]}
plots:
  - {kind: distribution}
  - {kind: distribution, metric: pim_percent}

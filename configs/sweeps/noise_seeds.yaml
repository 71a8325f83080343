# Sweep (c): the hand-tuned paper suite (the invented robot) under Gaussian noise on the measured
# angles for 20 seeds: confidence intervals on the ordering of Tables 4.3 and 4.4 (summary.md) and
# the MSE distributions per controller. The thesis gives no noise level; 0.1 deg standard deviation
# (a cheap sensor's, about 110 counts of the 409600-count encoder) spreads the runs enough to
# rank them; at 0.01 deg every seed gives the same ordering.
name: noise_seeds
base: ../paper_handtuned.yaml
set:
  sensor.noise_std_deg: 0.1
axes:
  - {key: seed, values: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]}
plots:
  - {kind: distribution}
  - {kind: distribution, metric: pim_percent}

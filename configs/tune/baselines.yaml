# The thesis's five controllers and the baselines (configs/baselines.yaml, on the thesis's plant),
# each tuned by CMA-ES with the same budget, sampler and seed, on both robots at once (one parameter
# set per controller), under Sec. 4.4.1's comparable-effort rule: on each joint of each robot, in
# each training run, the RMS torque at most 1.05 x the hand-tuned PD's.
#
# Spaces: every controller that reads the shared Kp and Kd tunes them per joint (log, about half a
# decade to a decade around the main job's Kp = 1783 and Kd = 23.18, which the 5 ms period and one
# tick of delay bound from above); the fuzzy ones also K_u and the normalisation ranges, IT2 also m
# and the FOU, the varying ones also Lambda and F (as configs/tune/paper.yaml); each baseline its own
# keys. Computed torque tunes its bandwidth and damping ratio alone.
#
# Training: 60 s (the thesis's window) with 0.01 deg of encoder noise, two seeds. Held out: other
# seeds; a 10 kg payload the plant gets at t = 0 and no controller's model knows (a payload change
# acts on the plant only); and every model-based controller's model wrong (friction x 0.7, masses
# and inertias x 1.2, damping x 0.7).
#
# Budget: 120 evaluations each (12 studies; on the 2-core machine with --workers 2, see
# docs/thesis.md for the wall time).
name: baselines
base: ../baselines.yaml
controllers:
  - name: PD
    space: &pd
      - {key: tuning.kp.0, low: 300, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 300, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 3, high: 100, scale: log}
  - name: T1 fixed
    space: &t1
      - {key: tuning.kp.0, low: 300, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 300, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 3, high: 100, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
  - name: T1 varying
    space:
      - {key: tuning.kp.0, low: 300, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 300, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 3, high: 100, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
      - {key: lambda.0, low: 0.05, high: 5, scale: log}
      - {key: lambda.1, low: 0.04, high: 4, scale: log}
      - {key: tuning.adaptation_gain, low: 1, high: 100, scale: log}
  - name: IT2 fixed
    space:
      - {key: tuning.kp.0, low: 300, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 300, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 3, high: 100, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
      - {key: tuning.m, low: 0.0005, high: 5, scale: log}
      - {key: tuning.fou_half_width, low: 0.02, high: 0.45}
  - name: IT2 varying
    space:
      - {key: tuning.kp.0, low: 300, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 300, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 3, high: 100, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
      - {key: tuning.m, low: 0.0005, high: 5, scale: log}
      - {key: tuning.fou_half_width, low: 0.02, high: 0.45}
      - {key: lambda.0, low: 0.1, high: 10, scale: log}
      - {key: lambda.1, low: 0.19, high: 19, scale: log}
      - {key: tuning.adaptation_gain, low: 1, high: 100, scale: log}
  - name: PID
    space:
      - {key: tuning.kp.0, low: 300, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 300, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 3, high: 100, scale: log}
      - {key: ki, low: 100, high: 100000, scale: log}
      - {key: integral_limit, low: 1, high: 60, scale: log}
  - {name: PD+G, space: *pd}
  - {name: PD+F, space: *pd}
  - {name: PD+F+G, space: *pd}
  - name: CT
    space:
      - {key: bandwidth_hz, low: 0.5, high: 20, scale: log}
      - {key: damping_ratio, low: 0.4, high: 2.5, scale: log}
  - name: SMC
    space:
      - {key: tuning.kp.0, low: 300, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 300, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 3, high: 100, scale: log}
      - {key: slope, low: 5, high: 500, scale: log}
      - {key: switching_gain, low: 0.5, high: 50, scale: log}
      - {key: boundary_layer_deg_s, low: 1, high: 100, scale: log}
  - name: SMC+M
    space:
      - {key: tuning.kp.0, low: 30, high: 10000, scale: log}
      - {key: tuning.kp.1, low: 30, high: 10000, scale: log}
      - {key: tuning.kd.0, low: 0.3, high: 100, scale: log}
      - {key: tuning.kd.1, low: 0.3, high: 100, scale: log}
      - {key: slope, low: 2, high: 200, scale: log}
      - {key: switching_gain, low: 1, high: 200, scale: log}
      - {key: boundary_layer_deg_s, low: 2, high: 200, scale: log}
objective: {metric: mse_deg2, reduce: sum}
effort: {ratio: 1.05}
budget: 120
sampler: {kind: cmaes, seed: 0, population: 10}
training:
  seeds: [1, 2]
  conditions:
    - {name: noisy, set: {sensor.noise_std_deg: 0.01}}
held_out:
  seeds: [101, 102, 103, 104, 105]
  conditions:
    - {name: noisy, set: {sensor.noise_std_deg: 0.01}}
    - {name: payload-10kg, set: {sensor.noise_std_deg: 0.01, payload_changes: [{time: 0.0, mass: 10.0}]}}
    - name: model-error
      set: {sensor.noise_std_deg: 0.01}
      model_scale: {friction: 0.7, mass: 1.2, damping: 0.7}

# The thesis's question, asked fairly: does IT2 beat T1, fixed and varying, when every controller
# is tuned as well as the others? The five controllers of Sec. 4.4 on the invented robot
# (configs/paper_handtuned.yaml, where these numbers were made), each tuned by CMA-ES with the same
# budget, sampler and seed, on both robots at once (one parameter set per controller, as the thesis
# uses one), under Sec. 4.4.1's comparable-effort rule: on each joint of each robot, in each
# training run, the RMS torque at most 1.05 x the hand-tuned PD's.
#
# Spaces: every controller tunes its PD gains per joint (perpendicular joint 2 carries ~25 N*m of
# gravity that the hand-tuned Kp = 150 meets with a steady error); the fuzzy ones also K_u and the
# normalisation ranges; IT2 also m (n is fixed: with K_u it would only rescale the output) and the
# FOU; the varying ones also Lambda and F. T1's k = m + n is absorbed by K_u, so T1 tunes neither.
# Bounds: about a decade either side of the hand-tuned values, log-scaled.
#
# Training: 60 s (the thesis's window) with 0.01 deg of encoder noise, two seeds. Held out: other
# seeds; a 5-minute run; a 10 kg payload (tuned at 6.8 kg); a sine twice as fast.
#
# Budget: 300 evaluations each. At 120 the 10- and 12-parameter studies were still falling and
# ranked the fuzzy controllers differently (docs/guide/tuning.md); on the 2-core machine with
# --workers 2, 120 took 10 min and going on to 300 took 15 min more.
name: paper
base: ../paper_handtuned.yaml
controllers:
  - name: PD
    space:
      - {key: tuning.kp.0, low: 30, high: 3000, scale: log}
      - {key: tuning.kp.1, low: 30, high: 3000, scale: log}
      - {key: tuning.kd.0, low: 2, high: 60, scale: log}
      - {key: tuning.kd.1, low: 2, high: 60, scale: log}
  - name: T1 fixed
    space:
      - {key: tuning.kp.0, low: 30, high: 3000, scale: log}
      - {key: tuning.kp.1, low: 30, high: 3000, scale: log}
      - {key: tuning.kd.0, low: 2, high: 60, scale: log}
      - {key: tuning.kd.1, low: 2, high: 60, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
  - name: T1 varying
    space:
      - {key: tuning.kp.0, low: 30, high: 3000, scale: log}
      - {key: tuning.kp.1, low: 30, high: 3000, scale: log}
      - {key: tuning.kd.0, low: 2, high: 60, scale: log}
      - {key: tuning.kd.1, low: 2, high: 60, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
      - {key: lambda.0, low: 0.05, high: 5, scale: log}
      - {key: lambda.1, low: 0.04, high: 4, scale: log}
      - {key: tuning.adaptation_gain, low: 1, high: 100, scale: log}
  - name: IT2 fixed
    space:
      - {key: tuning.kp.0, low: 30, high: 3000, scale: log}
      - {key: tuning.kp.1, low: 30, high: 3000, scale: log}
      - {key: tuning.kd.0, low: 2, high: 60, scale: log}
      - {key: tuning.kd.1, low: 2, high: 60, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
      - {key: tuning.m, low: 0.05, high: 0.95}
      - {key: tuning.fou_half_width, low: 0.02, high: 0.45}
  - name: IT2 varying
    space:
      - {key: tuning.kp.0, low: 30, high: 3000, scale: log}
      - {key: tuning.kp.1, low: 30, high: 3000, scale: log}
      - {key: tuning.kd.0, low: 2, high: 60, scale: log}
      - {key: tuning.kd.1, low: 2, high: 60, scale: log}
      - {key: tuning.fuzzy_gain, low: 1, high: 100, scale: log}
      - {key: tuning.e_range_deg, low: 0.2, high: 20, scale: log}
      - {key: tuning.e_dot_range_deg_s, low: 1, high: 100, scale: log}
      - {key: tuning.m, low: 0.05, high: 0.95}
      - {key: tuning.fou_half_width, low: 0.02, high: 0.45}
      - {key: lambda.0, low: 0.1, high: 10, scale: log}
      - {key: lambda.1, low: 0.19, high: 19, scale: log}
      - {key: tuning.adaptation_gain, low: 1, high: 100, scale: log}
objective: {metric: mse_deg2, reduce: sum}
effort: {ratio: 1.05}
budget: 300
sampler: {kind: cmaes, seed: 0, population: 10}
training:
  seeds: [1, 2]
  conditions:
    - {name: noisy, set: {sensor.noise_std_deg: 0.01}}
held_out:
  seeds: [101, 102, 103, 104, 105]
  conditions:
    - {name: noisy, set: {sensor.noise_std_deg: 0.01}}
    - {name: noisy-5min, set: {sensor.noise_std_deg: 0.01, sim.duration: 300.0}}
    - {name: payload-10kg, set: {sensor.noise_std_deg: 0.01, robots.*.modules.payload.params.mass: 10.0}}
    - {name: sine-0.1Hz, set: {sensor.noise_std_deg: 0.01, reference.frequency_hz: 0.1}}

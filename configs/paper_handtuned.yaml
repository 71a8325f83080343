# Sec. 4.4 on the simulated MRR: both configurations × the five controllers of Tables 4.3-4.4.
#
# Tuning, as the thesis did it (Sec. 4.4.1), retuned to the simulated plant's SI units:
#   1. PD first: Kp and Kd raised until the parallel robot tracks the 90°, 0.05 Hz sine (4.51)
#      with an MSE of the order of the thesis's (about 1 deg²) and the loop stays well damped
#      at 100 Hz (Kd·T/J stays below 0.5 even for the unloaded joint 2, J ≈ 0.4 kg·m²).
#   2. Then small m and n, with the fuzzy output gain K_u and the normalisation ranges, so that
#      the fuzzy term corrects errors of a few degrees without raising the RMS torque much.
#   3. T1 uses the same m and n through k = m + n (its consequents scaled by k); the varying
#      controllers use the same m and n as the fixed ones, one F for both, and their own Λ,
#      scaled from the thesis's Λ_IT2 = diag(0.001, 0.0019) and Λ_T1 = diag(0.0005, 0.0004).
# Kp, Kd, m, n, F and the ranges are shared by all five controllers (the tuning block), so the
# comparison rules of Sec. 4.4.1 cannot be bent per controller.
#
# Beyond the thesis, for runs longer and noisier than its 60 s (docs/guide/sensing.md, "Long noisy runs"):
#   - the rate estimate comes from a model-based observer with a disturbance state (sensor.rate,
#     docs/rate-estimators.md): the robot's own model predicts each tick from the applied torque,
#     the encoder corrects it, and a held acceleration per joint takes up what the model lacks.
#     sigma_j = 3 rad/s^3 of 1, 3, 10 and 30: the smallest worst rate error over the plant's model
#     and a 10 kg payload the model lacks at 0, 0.01 and 0.1 deg, among those that on a quantised
#     run err at most half the difference's. At 0.1 deg it brings every fuzzy controller's RMS
#     torque within 1.1x PD's (the thesis's difference, and the 10 Hz low-pass this config had
#     before: 2.6x and 2.9x). {kind: lowpass, cutoff_hz: 10.0} is the former choice;
#     {kind: difference} the thesis's;
#   - the varying controllers' gradient law has sigma-modification, sigma = 0.03 (Theta - Theta_0
#     leaks at sigma/f = 0.003 /s), and a dead zone on r of three standard deviations of the
#     noise the sensor puts on r (sized per run): without them Theta drifts without bound under
#     noise. Chosen by the soak runs (docs/guide/sensing.md); they move the 60 s MSEs by at most 2 %.
name: paper_handtuned
robots: [parallel, perpendicular]
sim:
  physics_dt: 0.001
  control_period: 0.01
  duration: 60.0
sensor:
  encoder_counts_per_rev: 409600
  noise_std_deg: 0.0
  rate: {kind: observer, disturbance: acceleration, process_std: 3.0}
reference: {kind: sine, amplitude_deg: 90.0, frequency_hz: 0.05}
tuning:
  kp: 150.0
  kd: 15.0
  m: 0.45
  n: 0.55
  fuzzy_gain: 10.0
  e_range_deg: 2.0
  e_dot_range_deg_s: 10.0
  adaptation_gain: 10.0
controllers:
  - {name: PD, type: pd}
  - {name: T1 fixed, type: fuzzy_fixed, sets: t1}
  - {name: T1 varying, type: fuzzy_varying, sets: t1, lambda: [0.5, 0.4], robust: [{kind: sigma, sigma: 0.03}, {kind: dead_zone}]}
  - {name: IT2 fixed, type: fuzzy_fixed, sets: it2}
  - {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9], robust: [{kind: sigma, sigma: 0.03}, {kind: dead_zone}]}
baseline: PD
seed: 0

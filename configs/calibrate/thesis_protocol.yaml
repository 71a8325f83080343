# The five controllers of Sec. 4.4 exactly as the thesis defines them, for the thesis's protocol on a
# calibrated plant (configs/calibrate/thesis_plant.yaml's protocol writes each plant's keys and its
# Kp, Kd into this and tunes m and n of IT2 fixed). What the thesis leaves open is fixed here:
#   - the rate estimate is the plain difference of the encoder angle (the thesis's DSP), pinned here
#     so that a change of configs/paper_handtuned.yaml's estimator does not move the study;
#   - no robust modification of the adaptive law (the thesis has none), no noise, 60 s;
#   - the normalisation e_n = e / 2 deg, edot_n = edot / (10 deg/s) and K_u = 10 N*m per unit of fuzzy
#     output are configs/paper_handtuned.yaml's; m and n are tuned per plant, so K_u only sets their unit;
#   - Lambda and F in those normalised units: F = 10 I, as printed (F_ii = 10); Lambda is the thesis's
#     Lambda_IT2 = diag(0.001, 0.0019) and Lambda_T1 = diag(0.0005, 0.0004) times 1000, as in
#     configs/paper_handtuned.yaml (r = edot_n + Lambda e_n; the thesis's own units of e are unknown);
#   - the IT2 footprint is fixed at the default half-width 0.2 on the normalised universe (Fig. 4.1 is
#     figure-only), for every plant.
name: thesis-protocol
robots: [parallel, perpendicular]
sim:
  physics_dt: 0.001
  control_period: 0.01
  duration: 60.0
sensor:
  encoder_counts_per_rev: 409600
  noise_std_deg: 0.0
  rate: {kind: difference}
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
  fou_half_width: 0.2
controllers:
  - {name: PD, type: pd}
  - {name: T1 fixed, type: fuzzy_fixed, sets: t1}
  - {name: T1 varying, type: fuzzy_varying, sets: t1, lambda: [0.5, 0.4]}
  - {name: IT2 fixed, type: fuzzy_fixed, sets: it2}
  - {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9]}
baseline: PD
seed: 0

# Sec. 4.4 on the thesis's plant: both configurations x the five controllers of Tables 4.3-4.4, with
# the thesis's own protocol, so that every cell prints beside the thesis's.
#
# Where each number comes from:
#   - The robots, configs/robots/thesis_plant_*.yaml: the standard parallel and perpendicular robots
#     (models/, 6.8 kg payload) with the Coulomb friction, viscous damping and armature per joint of
#     the calibration's centre. configs/calibrate/thesis_plant.yaml found every plant on which our PD
#     reproduces the thesis's four PD cells within its tolerance of +-10 % (24 of 3248 evaluated); the
#     centre is the accepted plant nearest the middle of that set: variant per-sample (the thesis's
#     Kp = 0.25 and Kd = 0.65 in one unit scale with edot a per-sample difference, Kd = 2.6 T Kp),
#     box 2 trial 46.
#   - sim.control_period (5 ms), sim.delay_ticks (1), tuning.kp and tuning.kd: the same plant's loop
#     keys and PD gains.
#   - tuning.m and tuning.n: the thesis's protocol (Sec. 4.4.1, configs/calibrate/thesis_protocol.yaml)
#     on that plant, which tuned IT2 fixed's m and n with CMA-ES (36 trials, RMS torque within 1.05x PD's).
#   - Everything else is thesis_protocol.yaml's: the plain backward-difference rate estimate (the DSP's),
#     no robust modification of the adaptive law, no noise, the (4.51) sine over the 60 s window, the
#     normalisation (2 deg, 10 deg/s), K_u = 10 N*m, F = 10 I, the thesis's Lambda x 1000 and the IT2
#     footprint half-width 0.2 (Fig. 4.1 is figure-only).
# Every number above is the centre's rounded to 4 significant digits, rebuilt from the study's committed
# outputs (configs/calibrate/thesis_plant/) by `python scripts/rebuild_thesis_plant.py`; a test holds
# this file and the robot files to that command's output. Rounded, the PD cells are within +-10 % of the
# thesis's (docs/thesis.md).
#
# The 60 s noise-free window is the thesis's; for longer, noisier runs (a rate observer, sigma
# modification and a dead zone) see configs/paper_handtuned.yaml and docs/guide/sensing.md.
name: paper
robots:
  - robots/thesis_plant_parallel.yaml
  - robots/thesis_plant_perpendicular.yaml
sim:
  physics_dt: 0.001
  control_period: 0.005
  duration: 60.0
  delay_ticks: 1
sensor:
  encoder_counts_per_rev: 409600
  noise_std_deg: 0.0
  rate: {kind: difference}
reference: {kind: sine, amplitude_deg: 90.0, frequency_hz: 0.05}
tuning:
  kp: 1783.0
  kd: 23.18
  m: 0.001433
  n: 2.429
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

# thesis_protocol.yaml on thesis_plant: the accepted plant nearest the centre of the set (variant per-sample, box 2 trial 46); PD MSE / target: parallel j1 0.916, parallel j2 0.930, perpendicular j1 0.967, perpendicular j2 0.937; tuning.m, tuning.n tuned by the protocol
name: paper_thesis_plant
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
reference:
  kind: sine
  amplitude_deg: 90.0
  frequency_hz: 0.05
tuning:
  kp: 1782.915592414134
  kd: 23.17790270138374
  m: 0.0014331702954614707
  n: 2.4292780139360666
  fuzzy_gain: 10.0
  e_range_deg: 2.0
  e_dot_range_deg_s: 10.0
  adaptation_gain: 10.0
  fou_half_width: 0.2
controllers:
- name: PD
  type: pd
- name: T1 fixed
  type: fuzzy_fixed
  sets: t1
- name: T1 varying
  type: fuzzy_varying
  sets: t1
  lambda:
  - 0.5
  - 0.4
- name: IT2 fixed
  type: fuzzy_fixed
  sets: it2
- name: IT2 varying
  type: fuzzy_varying
  sets: it2
  lambda:
  - 1.0
  - 1.9
baseline: PD
seed: 0

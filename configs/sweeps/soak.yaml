# The soak suite: the hand-tuned paper suite (configs/paper_handtuned.yaml, the invented robot:
# both robots x the five controllers, its tuning) for one hour of simulated time under encoder
# noise of 0, 0.01 and 0.1 deg, with the metrics per 5-minute interval (drift curves). Run it with
# `python scripts/soak.py`, which also judges every run: RMS torque in the last interval <= 1.5x
# PD's, MSE in the last interval <= 1.2x the run's best and <= PD's, max |Theta - Theta_0| in the
# last interval <= 1.05x the interval before (mrrsim.analysis.soak).
name: soak
base: ../paper_handtuned.yaml
set:
  sim.duration: 3600.0
  window.interval: 300.0
axes:
  - {key: sensor.noise_std_deg, label: noise_deg, values: [0.0, 0.01, 0.1]}
batch_points: 1

# PD against a PID of the plugin pid_controller.py (docs/writing-a-controller.md), on the paper's
# robots and reference for 20 s: `mrrsim run examples/plugins/pid.yaml`.
name: pid
plugins: [pid_controller.py]
robots: [parallel, perpendicular]
sim: {duration: 20.0}
sensor: {rate: {kind: lowpass, cutoff_hz: 10.0}}
reference: {kind: sine, amplitude_deg: 90.0, frequency_hz: 0.05}
tuning: {kp: 150.0, kd: 15.0, m: 0.45, n: 0.55, fuzzy_gain: 10.0, e_range_deg: 2.0, e_dot_range_deg_s: 10.0}
controllers:
  - {name: PD, type: pd}
  - {name: PID, type: numpy_pid, ki: 300.0}
  - {name: IT2 fixed, type: fuzzy_fixed, sets: it2}

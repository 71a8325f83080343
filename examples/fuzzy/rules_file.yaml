# A rule base from a MATLAB .fis file as a controller's (docs/guide/interchange.md): PD against
# controller_it2.fis run fixed and with its consequents adapted, on the paper's robots and
# reference for 20 s: `mrrsim run examples/fuzzy/rules_file.yaml`.
name: rules_file
robots: [parallel, perpendicular]
sim: {duration: 20.0}
sensor: {rate: {kind: lowpass, cutoff_hz: 10.0}}
reference: {kind: sine, amplitude_deg: 90.0, frequency_hz: 0.05}
tuning: {kp: 150.0, kd: 15.0, m: 0.45, n: 0.55, fuzzy_gain: 10.0, e_range_deg: 2.0, e_dot_range_deg_s: 10.0}
controllers:
  - {name: PD, type: pd}
  - {name: mine, type: fuzzy_fixed, sets: it2, rules_file: controller_it2.fis}   # engine: the file's type reduction
  - {name: mine adapted, type: fuzzy_varying, sets: it2, lambda: 1.0, engine: tsk5, rules_file: controller_it2.fis,
     rules_inputs: [e_n, de_n]}   # which of the file's inputs are e_n and ė_n (default: its first two)

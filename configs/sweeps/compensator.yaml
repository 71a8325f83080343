# Sweep (d): where the compensator u_e of (4.22) starts to matter. The thesis omits u_e because,
# for its 0.05 Hz sine, V_m(q_d' + Lambda e) is small beside u_PD and u_Fuzzy (Sec. 4.4.1). Here
# the reference's frequency against the IT2 varying controller without and with the default
# compensator (mrrsim.control.compensator), on both configurations, PD as the baseline. The
# amplitude is 45 deg, so that 0.5 Hz stays inside the joints' 12.6 rad/s rate limit (at 90 deg
# and 0.5 Hz every controller, PD included, leaves it); 30 s per run, the adaptation's start
# included in the MSE.
name: compensator
base: ../paper_handtuned.yaml
set:
  sim.duration: 30.0
  reference.amplitude_deg: 45.0
  controllers:
    - {name: PD, type: pd}
    - {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9], robust: [{kind: sigma, sigma: 0.03}, {kind: dead_zone}]}
    - {name: IT2 varying + u_e, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9], robust: [{kind: sigma, sigma: 0.03}, {kind: dead_zone}], compensator: {}}
axes:
  - {key: reference.frequency_hz, label: frequency_hz, values: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5]}
plots:
  - {kind: line, x: frequency_hz}
  - {kind: line, x: frequency_hz, metric: pim_percent}
  - {kind: line, x: frequency_hz, metric: rms_torque_nm}

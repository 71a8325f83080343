# The thesis's five controllers against the baselines a control engineer would try first, on the
# thesis's plant with the thesis's protocol: everything but the controllers is the main job's
# (extends: paper.yaml), so every number of the plant, the loop and the shared tuning block lives
# there once. `mrrsim run configs/baselines.yaml`; the table in docs/thesis.md comes from
# `python scripts/baselines_table.py`, and configs/tune/baselines.yaml tunes every controller here.
#
# The baselines' own keys, hand-tuned (each the first value tried, but where said; none was
# searched):
#   - PID: the shared Kp and Kd, Ki = 3566 N*m/(rad*s) (2 Kp per second), its term held within 20 N*m.
#   - PD + g, PD + friction (Coulomb and viscous, fed forward at the reference's velocity with
#     tanh(v / 1 deg/s)), both: the shared Kp and Kd.
#   - Computed torque: the error's own dynamics at 4 Hz, critically damped (about the bandwidth of
#     the shared PD on joint 1's inertia), with the friction model.
#   - Sliding mode: lambda = Kp / Kd (so that Kd*s is the PD), K = 10 N*m over a 5 deg/s layer;
#     through the model, lambda = 25 1/s and K = 20 rad/s^2 over a 20 deg/s layer (over 5 deg/s, K/phi
#     = 229 1/s chattered against the 5 ms period and sat at the limit on a third of the ticks), with
#     friction.
# Every model-based controller holds the plant's own model (the best case: its model is exact).
name: baselines
extends: paper.yaml
controllers:
  - {name: PD, type: pd}
  - {name: T1 fixed, type: fuzzy_fixed, sets: t1}
  - {name: T1 varying, type: fuzzy_varying, sets: t1, lambda: [0.5, 0.4]}
  - {name: IT2 fixed, type: fuzzy_fixed, sets: it2}
  - {name: IT2 varying, type: fuzzy_varying, sets: it2, lambda: [1.0, 1.9]}
  - {name: PID, type: pid, ki: 3566.0, integral_limit: 20.0}
  - {name: PD+G, type: pd_gravity}
  - {name: PD+F, type: pd_friction}
  - {name: PD+F+G, type: pd_friction, gravity: true}
  - {name: CT, type: computed_torque, bandwidth_hz: 4.0}
  - {name: SMC, type: sliding_mode, slope: 76.92, switching_gain: 10.0, boundary_layer_deg_s: 5.0}
  - {name: SMC+M, type: sliding_mode, slope: 25.0, switching_gain: 20.0, boundary_layer_deg_s: 20.0, uses_model: true, friction: true}

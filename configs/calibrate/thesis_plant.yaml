# Every plant consistent with the thesis's PD column (issue 33): the plants, and the mappings of the
# thesis's PD gains, on which our PD reproduces the four PD cells of Tables 4.3/4.4 within ±10 % (the
# tolerance below, and why not 5 %), then the thesis's own protocol (Sec. 4.4.1) on a spread of them.
#
# The world is the thesis's: 60 s, no noise, the (4.51) sine (90 deg, 0.05 Hz), 6.8 kg, both
# configurations; the rate estimate the plain difference (pinned here). Everything else about the
# plant stays as models/ has it (link masses and lengths, gear 100, rotor inertia, the 80 N*m limit).
#
# Searched, per joint: Coulomb friction, viscous damping and armature (log scales, a decade or more
# either side of what fits); the control period among 5, 10 and 20 ms and a command delay of 0-2 ticks
# (the CAN bus limited the rate, Sec. 4.4.1); and the PD gains in three variants:
#   per-second: the thesis's Kp = 0.25, Kd = 0.65 times one unit scale s = Kp / 0.25, with e and edot
#               in one time unit, so Kd = 2.6 s * Kp;
#   per-sample: the same scale with the DSP's edot a per-sample difference, so Kd = 2.6 T * Kp;
#   free:       Kp and Kd each free.
# One Kp and one Kd for both joints, as the thesis prints one.
name: thesis_plant
base: ../paper_handtuned.yaml
set:
  controllers: [{name: PD, type: pd}]
  sensor.rate: {kind: difference}
  sensor.noise_std_deg: 0.0
controllers:
  - name: PD
    label: per-second
    space:
      - &f1 {key: robots.*.joints.joint1.friction, scope: experiment, low: 2, high: 200, scale: log}
      - &f2 {key: robots.*.joints.joint2.friction, scope: experiment, low: 2, high: 200, scale: log}
      - &d1 {key: robots.*.joints.joint1.damping, scope: experiment, low: 0.1, high: 100, scale: log}
      - &d2 {key: robots.*.joints.joint2.damping, scope: experiment, low: 0.1, high: 100, scale: log}
      - &a1 {key: robots.*.joints.joint1.armature, scope: experiment, low: 0.01, high: 5, scale: log}
      - &a2 {key: robots.*.joints.joint2.armature, scope: experiment, low: 0.01, high: 5, scale: log}
      - &period {key: sim.control_period, scope: experiment, values: [0.01, 0.005, 0.02]}
      - &delay {key: sim.delay_ticks, scope: experiment, low: 0, high: 2, integer: true}
      - {key: tuning.kp, low: 30, high: 30000, scale: log, coupled: [{key: tuning.kd, factor: 2.6}]}
  - name: PD
    label: per-sample
    space:
      - *f1
      - *f2
      - *d1
      - *d2
      - *a1
      - *a2
      - *period
      - *delay
      - {key: tuning.kp, low: 30, high: 30000, scale: log, coupled: [{key: tuning.kd, factor: 2.6, per: sim.control_period}]}
  - name: PD
    label: free
    space:
      - *f1
      - *f2
      - *d1
      - *d2
      - *a1
      - *a2
      - *period
      - *delay
      - {key: tuning.kp, low: 30, high: 30000, scale: log}
      - {key: tuning.kd, low: 0.3, high: 3000, scale: log}
objective:  # the rms over the four cells of |log(ours / thesis)|: smooth, so CMA-ES follows it
  metric: mse_deg2
  reduce: rms
  targets:
    - {robot: parallel, joint: 1, value: 1.2478}
    - {robot: parallel, joint: 2, value: 0.3323}
    - {robot: perpendicular, joint: 1, value: 1.1849}
    - {robot: perpendicular, joint: 2, value: 0.5709}
# Accepted: every PD cell within ±10 % of the thesis's. At ±5 % the set is so thin (friction over Kp is
# what the PD column sees, so it lies along a curve in the friction-gain space) that about 1 in 300
# quasi-random plants of a box around it falls inside; docs/thesis.md, "Tables 4.3/4.4 on every plant".
tolerance: 0.10
budget: 400
sampler: {kind: cmaes, seed: 0, population: 10}
sample: {points: 256, rounds: 4, enough: 60, near: 4.0, margin: 0.25, seed: 0}
protocol:
  plants: 24
  experiment: thesis_protocol.yaml
  tuned: IT2 fixed
  space:
    - {key: tuning.m, low: 0.001, high: 10, scale: log, start: 0.01}
    - {key: tuning.n, low: 0.001, high: 10, scale: log, start: 0.012}
  budget: 36
  sampler: {kind: cmaes, seed: 0, population: 7}
  effort: {ratio: 1.05}
  objective: {metric: mse_deg2, reduce: sum}

# Sweep (a): the m x n tuning of the IT2 fixed-parameter controller (4.7) that the thesis did by
# hand (Sec. 4.4.1), on a 20 x 20 grid, on the parallel robot with its 6.8 kg payload, over one
# period of the paper's reference (20 s of the 90 deg, 0.05 Hz sine). PD runs beside it as the
# PIm baseline. The hand-tuned suite's m = 0.45, n = 0.55 (configs/paper_handtuned.yaml).
name: mn_grid
base: ../paper_handtuned.yaml
set:
  robots: [parallel]
  sim.duration: 20.0
  controllers:
    - {name: PD, type: pd}
    - {name: IT2 fixed, type: fuzzy_fixed, sets: it2}
axes:
  - {key: tuning.m, label: m, linspace: {start: 0.05, stop: 1.0, num: 20}}
  - {key: tuning.n, label: n, linspace: {start: 0.05, stop: 1.0, num: 20}}
batch_points: 100
plots:
  - {kind: heatmap, x: m, y: n}
  - {kind: heatmap, x: m, y: n, metric: pim_percent}

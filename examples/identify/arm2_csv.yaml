# Fit the example URDF arm to a CSV log (arm2_log.csv): the format a real arm's logger writes
# (docs/guide/robots.md, "Logs as CSV"). The log is 2 s of examples/identify/excite.yaml on a plant
# that differs from the file (shoulder friction 3.0 N·m, elbow damping 0.6 N·m·s/rad, payload 5.5 kg),
# its measured angles and applied torques written out of the run's Parquet recording.
name: arm2_csv
robot: arm2
parameters:
  - {key: joints.shoulder.friction, low: 0, high: 10}
  - {key: joints.elbow.damping, low: 0, high: 10}
  - {key: payload.mass, low: 0.1, high: 20}
recordings:
  - {path: arm2_log.csv}

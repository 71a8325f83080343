# Fit the example URDF arm's friction, damping, rotor inertia and payload to the newest recording of
# examples/identify/excite.yaml (mrrsim run examples/identify/excite.yaml --logs examples/identify/logs),
# or point path: at your own log: a CSV, a ROS 2 bag, an mrrsim MCAP or Parquet file.
name: arm2
robot: arm2
parameters:
  - {key: joints.*.friction, low: 0, high: 10}
  - {key: joints.*.damping, low: 0, high: 10}
  - {key: joints.*.rotor_inertia, low: 1.0e-6, high: 2.0e-4}
  - {key: payload.mass, low: 0.1, high: 20}
recordings:
  - {path: "logs/*-excite/arm2__pd.parquet"}

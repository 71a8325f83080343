# Fit the example URDF arm's friction, damping, rotor inertia and payload to one recording. Copy a
# recording here as excite.parquet (mrrsim run examples/identify/excite.yaml writes one in its run
# directory), or point path: at your own log (CSV, ROS 2 bag, mrrsim MCAP or Parquet).
name: arm2
robot: arm2
parameters:
  - {key: joints.*.friction, low: 0, high: 10}
  - {key: joints.*.damping, low: 0, high: 10}
  - {key: joints.*.rotor_inertia, low: 1.0e-6, high: 2.0e-4}
  - {key: payload.mass, low: 0.1, high: 20}
recordings:
  - {path: excite.parquet}

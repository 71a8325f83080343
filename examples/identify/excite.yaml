# Excitation run for identification: 2 s of PD tracking a two-tone multisine on the example URDF arm,
# with encoder noise, recorded as MCAP and Parquet. It stands in for a log of the real arm: give it a
# plant that differs from the robot file (docs/guide/robots.md: --set robots.0.joints.shoulder.friction=3 ...).
name: excite
robots: [arm2]
sim: {physics_dt: 0.001, control_period: 0.01, duration: 2.0}
sensor: {encoder_counts_per_rev: 409600, noise_std_deg: 0.01}
reference: {kind: multisine, components: [{amplitude_deg: [40, 30], frequency_hz: [0.7, 1.1]}, {amplitude_deg: [20, 25], frequency_hz: [1.9, 0.4], phase_deg: 30}]}
tuning: {kp: 150.0, kd: 15.0, m: 0.45, n: 0.55, fuzzy_gain: 10.0, e_range_deg: 2.0, e_dot_range_deg_s: 10.0}
controllers: [{name: PD, type: pd}]
record: {sinks: [mcap, parquet]}

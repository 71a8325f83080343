# The example robot file: a 2-DOF arm in URDF (models/arm2.urdf), the parallel configuration of
# Sec. 4.4 written out link by link (scripts/build_models.py). URDF carries the links' inertia, the
# joints' range, torque limit (effort), damping and Coulomb friction, but no actuators and no rotor
# inertia: the drives below add them, with the joint module's values (models/README.md).
name: arm2
file: ../../models/arm2.urdf
joints:
  - {name: shoulder, gear_ratio: 100, rotor_inertia: 3.7e-5}
  - {name: elbow, gear_ratio: 100, rotor_inertia: 3.7e-5}
other_joints: held
payload: {body: payload_payload}

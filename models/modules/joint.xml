<mujoco model="joint">
  <!-- Joint module: housing (stator, harmonic drive, electronics) and an output flange that
       turns about the module's local z axis. The input interface is the module origin, the
       output interface the site mount_out on the flange. Values: models/README.md. -->
  <compiler angle="radian"/>
  <worldbody>
    <body name="housing">
      <geom name="housing" type="cylinder" size="0.05 0.06" pos="0 0 0.06" mass="1.6" rgba="0.15 0.35 0.6 1" contype="0" conaffinity="0"/>
      <body name="output" pos="0 0 0.12">
        <joint name="hinge" type="hinge" axis="0 0 1" limited="true" range="-2.9670597283903604 2.9670597283903604"
               damping="1.0" frictionloss="2.0" actuatorfrclimited="true" actuatorfrcrange="-80 80"/>
        <geom name="flange" type="cylinder" size="0.045 0.01" pos="0 0 0.01" mass="0.3" rgba="0.7 0.7 0.72 1" contype="0" conaffinity="0"/>
        <site name="mount_out" pos="0 0 0.02"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <!-- ctrl is the motor-side torque (N·m); the joint sees gear·ctrl. armature is the rotor
         plus wave-generator inertia on the motor side: MuJoCo 4 reflects it as gear²·armature. -->
    <motor name="motor" joint="hinge" gear="100" armature="3.7e-05" ctrllimited="true" ctrlrange="-0.8 0.8"/>
  </actuator>
</mujoco>

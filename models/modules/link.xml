<mujoco model="link">
  <!-- Link module: a straight beam along the local x axis, input at the origin, output at
       mount_out on the top face of the far end. Inertia is that of a uniform box of the
       module's mass (the real tube is hollow; see models/README.md). -->
  <compiler angle="radian"/>
  <worldbody>
    <body name="link">
      <geom name="beam" type="box" size="0.175 0.025 0.025" pos="0.175 0 0.025" mass="1.0" rgba="0.8 0.8 0.82 1" contype="0" conaffinity="0"/>
      <site name="mount_out" pos="0.35 0 0.05"/>
    </body>
  </worldbody>
</mujoco>

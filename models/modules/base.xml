<mujoco model="base">
  <!-- Fixed base: a floor plate and pedestal; welded to the world, so its mass never moves. -->
  <compiler angle="radian"/>
  <worldbody>
    <body name="base">
      <geom name="plate" type="cylinder" size="0.12 0.01" pos="0 0 0.01" mass="6" rgba="0.25 0.25 0.28 1" contype="0" conaffinity="0"/>
      <geom name="pedestal" type="cylinder" size="0.06 0.1" pos="0 0 0.12" mass="4" rgba="0.35 0.35 0.38 1" contype="0" conaffinity="0"/>
      <site name="mount_out" pos="0 0 0.22"/>
    </body>
  </worldbody>
</mujoco>

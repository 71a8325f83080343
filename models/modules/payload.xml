<mujoco model="payload">
  <!-- Payload: the thesis's 6.8 kg mass (Sec. 4.4.1), a steel cube of 0.095 m resting on its
       mounting interface. -->
  <compiler angle="radian"/>
  <worldbody>
    <body name="payload">
      <geom name="mass" type="box" size="0.0475 0.0475 0.0475" pos="0 0 0.0475" mass="6.8" rgba="0.75 0.3 0.2 1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
</mujoco>

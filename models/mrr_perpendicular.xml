<mujoco model="mrr_perpendicular">
  <compiler angle="radian"/>
  <option timestep="0.001" integrator="implicitfast"/>
  <default>
    <default class="/"/>
    <default class="base/"/>
    <default class="base/joint1/"/>
    <default class="base/joint1/link1/"/>
    <default class="base/joint1/link1/joint2/"/>
    <default class="base/joint1/link1/joint2/link2/"/>
    <default class="base/joint1/link1/joint2/link2/payload/"/>
  </default>
  <worldbody>
    <body pos="0 0 0" quat="1 0 0 0" name="base/">
      <body name="base/base">
        <geom name="base/plate" class="base/" type="cylinder" contype="0" conaffinity="0" size="0.12 0.01" mass="6" pos="0 0 0.01" rgba="0.25 0.25 0.28 1"/>
        <geom name="base/pedestal" class="base/" type="cylinder" contype="0" conaffinity="0" size="0.06 0.1" mass="4" pos="0 0 0.12" rgba="0.35 0.35 0.38 1"/>
        <site name="base/mount_out" class="base/" pos="0 0 0.22"/>
        <body pos="0 0 0.22" quat="1 0 0 0" name="base/joint1/">
          <body name="base/joint1/housing">
            <geom name="base/joint1/housing" class="base/joint1/" type="cylinder" contype="0" conaffinity="0" size="0.05 0.06" mass="1.6" pos="0 0 0.06" rgba="0.15 0.35 0.6 1"/>
            <body name="base/joint1/output" pos="0 0 0.12">
              <joint name="base/joint1/hinge" class="base/joint1/" type="hinge" axis="0 0 1" limited="true" actuatorfrclimited="true" range="-2.96705972839 2.96705972839" actuatorfrcrange="-80 80" damping="1" frictionloss="2"/>
              <geom name="base/joint1/flange" class="base/joint1/" type="cylinder" contype="0" conaffinity="0" size="0.045 0.01" mass="0.3" pos="0 0 0.01" rgba="0.7 0.7 0.72 1"/>
              <site name="base/joint1/mount_out" class="base/joint1/" pos="0 0 0.02"/>
              <body pos="0 0 0.02" quat="1 0 0 0" name="base/joint1/link1/">
                <body name="base/joint1/link1/link">
                  <geom name="base/joint1/link1/beam" class="base/joint1/link1/" type="box" contype="0" conaffinity="0" size="0.175 0.025 0.025" mass="1" pos="0.175 0 0.025" rgba="0.8 0.8 0.82 1"/>
                  <site name="base/joint1/link1/mount_out" class="base/joint1/link1/" pos="0.35 0 0.05"/>
                  <body pos="0.35 0 0.05" quat="0.707106781187 -0.707106781187 0 0" name="base/joint1/link1/joint2/">
                    <body name="base/joint1/link1/joint2/housing">
                      <geom name="base/joint1/link1/joint2/housing" class="base/joint1/link1/joint2/" type="cylinder" contype="0" conaffinity="0" size="0.05 0.06" mass="1.6" pos="0 0 0.06" rgba="0.15 0.35 0.6 1"/>
                      <body name="base/joint1/link1/joint2/output" pos="0 0 0.12">
                        <joint name="base/joint1/link1/joint2/hinge" class="base/joint1/link1/joint2/" type="hinge" axis="0 0 1" limited="true" actuatorfrclimited="true" range="-2.96705972839 2.96705972839" actuatorfrcrange="-80 80" damping="1" frictionloss="2"/>
                        <geom name="base/joint1/link1/joint2/flange" class="base/joint1/link1/joint2/" type="cylinder" contype="0" conaffinity="0" size="0.045 0.01" mass="0.3" pos="0 0 0.01" rgba="0.7 0.7 0.72 1"/>
                        <site name="base/joint1/link1/joint2/mount_out" class="base/joint1/link1/joint2/" pos="0 0 0.02"/>
                        <body pos="0 0 0.02" quat="1 0 0 0" name="base/joint1/link1/joint2/link2/">
                          <body name="base/joint1/link1/joint2/link2/link">
                            <geom name="base/joint1/link1/joint2/link2/beam" class="base/joint1/link1/joint2/link2/" type="box" contype="0" conaffinity="0" size="0.175 0.025 0.025" mass="1" pos="0.175 0 0.025" rgba="0.8 0.8 0.82 1"/>
                            <site name="base/joint1/link1/joint2/link2/mount_out" class="base/joint1/link1/joint2/link2/" pos="0.35 0 0.05"/>
                            <body pos="0.35 0 0.05" quat="1 0 0 0" name="base/joint1/link1/joint2/link2/payload/">
                              <body name="base/joint1/link1/joint2/link2/payload/payload">
                                <geom name="base/joint1/link1/joint2/link2/payload/mass" class="base/joint1/link1/joint2/link2/payload/" type="box" contype="0" conaffinity="0" size="0.0475 0.0475 0.0475" mass="6.8" pos="0 0 0.0475" rgba="0.75 0.3 0.2 1"/>
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="base/joint1/motor" class="base/joint1/" ctrlrange="-0.8 0.8" ctrllimited="true" gear="100" armature="3.7e-05" joint="base/joint1/hinge"/>
    <motor name="base/joint1/link1/joint2/motor" class="base/joint1/link1/joint2/" ctrlrange="-0.8 0.8" ctrllimited="true" gear="100" armature="3.7e-05" joint="base/joint1/link1/joint2/hinge"/>
  </actuator>
  <custom>
    <text name="mrrsim_joints" data="base/joint1/hinge|base/joint1/link1/joint2/hinge"/>
    <text name="mrrsim_payload" data="base/joint1/link1/joint2/link2/payload/payload"/>
    <numeric name="mrrsim_payload_inertia" data="0.00150416666667 0.00150416666667 0.00150416666667"/>
  </custom>
</mujoco>

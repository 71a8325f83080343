<robot name="arm2">
  <link name="base">
  </link>
  <link name="base_base">
    <inertial>
      <origin xyz="0.0 0.0 0.054000000000000006" rpy="0.0 0.0 0.0"/>
      <mass value="10.0"/>
      <inertia ixx="0.06777333333333332" iyy="0.06777333333333332" izz="0.05039999999999999" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="base_plate">
      <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.12" length="0.02"/></geometry>
      <material name="base_base_0"><color rgba="0.25 0.25 0.28 1"/></material>
    </visual>
    <visual name="base_pedestal">
      <origin xyz="0.0 0.0 0.12" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
      <material name="base_base_1"><color rgba="0.35 0.35 0.38 1"/></material>
    </visual>
  </link>
  <link name="base_joint1">
  </link>
  <link name="joint1_housing">
    <inertial>
      <origin xyz="0.0 0.0 0.06" rpy="0.0 0.0 0.0"/>
      <mass value="1.6"/>
      <inertia ixx="0.0029200000000000007" iyy="0.0029200000000000007" izz="0.0020000000000000005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="joint1_housing">
      <origin xyz="0.0 0.0 0.06" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
      <material name="joint1_housing_2"><color rgba="0.15 0.35 0.6 1"/></material>
    </visual>
  </link>
  <link name="joint1_output">
    <inertial>
      <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00016187500000000002" iyy="0.00016187500000000002" izz="0.00030375" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="joint1_flange">
      <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.02"/></geometry>
      <material name="joint1_output_3"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <link name="joint1_link1">
  </link>
  <link name="link1_link">
    <inertial>
      <origin xyz="0.175 0.0 0.025" rpy="0.0 0.0 0.0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00041666666666666675" iyy="0.010416666666666666" izz="0.010416666666666666" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="link1_beam">
      <origin xyz="0.175 0.0 0.025" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.35 0.05 0.05"/></geometry>
      <material name="link1_link_4"><color rgba="0.8 0.8 0.82 1"/></material>
    </visual>
  </link>
  <link name="link1_joint2">
  </link>
  <link name="joint2_housing">
    <inertial>
      <origin xyz="0.0 0.0 0.06" rpy="0.0 0.0 0.0"/>
      <mass value="1.6"/>
      <inertia ixx="0.0029200000000000007" iyy="0.0029200000000000007" izz="0.0020000000000000005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="joint2_housing">
      <origin xyz="0.0 0.0 0.06" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.05" length="0.12"/></geometry>
      <material name="joint2_housing_5"><color rgba="0.15 0.35 0.6 1"/></material>
    </visual>
  </link>
  <link name="joint2_output">
    <inertial>
      <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00016187500000000002" iyy="0.00016187500000000002" izz="0.00030375" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="joint2_flange">
      <origin xyz="0.0 0.0 0.01" rpy="0.0 0.0 0.0"/>
      <geometry><cylinder radius="0.045" length="0.02"/></geometry>
      <material name="joint2_output_6"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <link name="joint2_link2">
  </link>
  <link name="link2_link">
    <inertial>
      <origin xyz="0.175 0.0 0.025" rpy="0.0 0.0 0.0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00041666666666666675" iyy="0.010416666666666666" izz="0.010416666666666666" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="link2_beam">
      <origin xyz="0.175 0.0 0.025" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.35 0.05 0.05"/></geometry>
      <material name="link2_link_7"><color rgba="0.8 0.8 0.82 1"/></material>
    </visual>
  </link>
  <link name="link2_payload">
  </link>
  <link name="payload_payload">
    <inertial>
      <origin xyz="0.0 0.0 0.0475" rpy="0.0 0.0 0.0"/>
      <mass value="6.8"/>
      <inertia ixx="0.010228333333333334" iyy="0.010228333333333334" izz="0.010228333333333334" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual name="payload_mass">
      <origin xyz="0.0 0.0 0.0475" rpy="0.0 0.0 0.0"/>
      <geometry><box size="0.095 0.095 0.095"/></geometry>
      <material name="payload_payload_8"><color rgba="0.75 0.3 0.2 1"/></material>
    </visual>
  </link>
  <joint name="base_base_fixed" type="fixed">
    <parent link="base"/>
    <child link="base_base"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="base_joint1_fixed" type="fixed">
    <parent link="base_base"/>
    <child link="base_joint1"/>
    <origin xyz="0.0 0.0 0.22" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="joint1_housing_fixed" type="fixed">
    <parent link="base_joint1"/>
    <child link="joint1_housing"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="joint1_housing"/>
    <child link="joint1_output"/>
    <origin xyz="0.0 0.0 0.12" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="80.0" velocity="10"/>
    <dynamics damping="1.0" friction="2.0"/>
  </joint>
  <joint name="joint1_link1_fixed" type="fixed">
    <parent link="joint1_output"/>
    <child link="joint1_link1"/>
    <origin xyz="0.0 0.0 0.02" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="link1_link_fixed" type="fixed">
    <parent link="joint1_link1"/>
    <child link="link1_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="link1_joint2_fixed" type="fixed">
    <parent link="link1_link"/>
    <child link="link1_joint2"/>
    <origin xyz="0.35 0.0 0.05" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="joint2_housing_fixed" type="fixed">
    <parent link="link1_joint2"/>
    <child link="joint2_housing"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="joint2_housing"/>
    <child link="joint2_output"/>
    <origin xyz="0.0 0.0 0.12" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="80.0" velocity="10"/>
    <dynamics damping="1.0" friction="2.0"/>
  </joint>
  <joint name="joint2_link2_fixed" type="fixed">
    <parent link="joint2_output"/>
    <child link="joint2_link2"/>
    <origin xyz="0.0 0.0 0.02" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="link2_link_fixed" type="fixed">
    <parent link="joint2_link2"/>
    <child link="link2_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="link2_payload_fixed" type="fixed">
    <parent link="link2_link"/>
    <child link="link2_payload"/>
    <origin xyz="0.35 0.0 0.05" rpy="0.0 0.0 0.0"/>
  </joint>
  <joint name="payload_payload_fixed" type="fixed">
    <parent link="link2_payload"/>
    <child link="payload_payload"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>

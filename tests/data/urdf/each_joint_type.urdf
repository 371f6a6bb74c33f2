<?xml version="1.0"?>
<!-- One joint of each supported type in a chain: base -revolute-> l1 -continuous-> l2
     -prismatic-> l3 -fixed-> tool. Used by tests/sim/robot_model_test.cc and bullet_robot_test.cc. -->
<robot name="each_joint_type">
  <link name="base">
    <collision><geometry><box size="0.2 0.1 0.05"/></geometry></collision>
  </link>
  <joint name="j_revolute" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 2"/>
    <limit lower="-1.5" upper="1.5" velocity="2" effort="30"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0.5"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>
    </inertial>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="j_continuous" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0 0.1 0"/>
      <mass value="1"/>
      <inertia ixx="0.004" ixy="0.001" ixz="0" iyy="0.003" iyz="0" izz="0.004"/>
    </inertial>
    <collision><origin xyz="0 0.1 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <joint name="j_prismatic" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="0.1" velocity="0.5" effort="100"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0 0.02 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <collision><geometry><box size="0.02 0.04 0.02"/></geometry></collision>
  </link>
  <joint name="j_fixed" type="fixed">
    <parent link="l3"/><child link="tool"/>
    <origin xyz="0 0.05 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="tool">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
</robot>

<?xml version="1.0"?>
<!-- hapnav microsurgery slave arm: 6 revolute joints, SI units. The tool link is a
     cylinder of radius 1 mm and length 45 mm; its tip is 45 mm along +z of tool_link. -->
<robot name="hapnav_microsurgery_arm">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="1.5"/><inertia ixx="0.00105" ixy="0" ixz="0" iyy="0.00105" iyz="0" izz="0.0012"/></inertial>
    <visual><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></visual>
    <collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.025"/><mass value="0.6"/><inertia ixx="0.00021875" ixy="0" ixz="0" iyy="0.00021875" iyz="0" izz="0.0001875"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><cylinder radius="0.025" length="0.05"/></geometry></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><cylinder radius="0.025" length="0.05"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <inertial><origin xyz="0 0 0.08"/><mass value="0.35"/><inertia ixx="0.000766354" ixy="0" ixz="0" iyy="0.000766354" iyz="0" izz="3.9375e-05"/></inertial>
    <visual><origin xyz="0 0 0.08"/><geometry><cylinder radius="0.015" length="0.16"/></geometry></visual>
    <collision><origin xyz="0 0 0.08"/><geometry><cylinder radius="0.015" length="0.16"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <inertial><origin xyz="0 0 0.07"/><mass value="0.25"/><inertia ixx="0.000417333" ixy="0" ixz="0" iyy="0.000417333" iyz="0" izz="1.8e-05"/></inertial>
    <visual><origin xyz="0 0 0.07"/><geometry><cylinder radius="0.012" length="0.14"/></geometry></visual>
    <collision><origin xyz="0 0 0.07"/><geometry><cylinder radius="0.012" length="0.14"/></geometry></collision>
  </link>
  <link name="wrist_link">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.08"/><inertia ixx="1.26667e-05" ixy="0" ixz="0" iyy="1.26667e-05" iyz="0" izz="4e-06"/></inertial>
    <visual><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.01" length="0.04"/></geometry></visual>
    <collision><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.01" length="0.04"/></geometry></collision>
  </link>
  <link name="wrist_pitch_link">
    <inertial><origin xyz="0 0 0.015"/><mass value="0.05"/><inertia ixx="4.55e-06" ixy="0" ixz="0" iyy="4.55e-06" iyz="0" izz="1.6e-06"/></inertial>
    <visual><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.008" length="0.03"/></geometry></visual>
    <collision><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.008" length="0.03"/></geometry></collision>
  </link>
  <link name="tool_link">
    <inertial><origin xyz="0 0 0.0225"/><mass value="0.002"/><inertia ixx="3.38e-07" ixy="0" ixz="0" iyy="3.38e-07" iyz="0" izz="1e-09"/></inertial>
    <visual><origin xyz="0 0 0.0225"/><geometry><cylinder radius="0.001" length="0.045"/></geometry></visual>
    <collision><origin xyz="0 0 0.0225"/><geometry><cylinder radius="0.001" length="0.045"/></geometry></collision>
  </link>
  <joint name="shoulder_yaw" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="20" velocity="1.5"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="20" velocity="1.5"/>
  </joint>
  <joint name="elbow_pitch" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="10" velocity="2.0"/>
  </joint>
  <joint name="wrist_roll" type="revolute">
    <parent link="forearm_link"/><child link="wrist_link"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="2" velocity="3.0"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_link"/><child link="wrist_pitch_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="2" velocity="3.0"/>
  </joint>
  <joint name="tool_roll" type="revolute">
    <parent link="wrist_pitch_link"/><child link="tool_link"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="0.5" velocity="4.0"/>
  </joint>
</robot>

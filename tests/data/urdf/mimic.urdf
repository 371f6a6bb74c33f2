<?xml version="1.0"?>
<!-- A master joint, a mimic of it, and a mimic of the mimic (a chain, resolved on load):
     q_slave = -2 q_master + 0.1;  q_chain = 0.5 q_slave + 0.2 = -q_master + 0.25. -->
<robot name="mimic">
  <link name="base"/>
  <joint name="j_master" type="revolute">
    <parent link="base"/><child link="finger_master"/>
    <origin xyz="0 0.05 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
  </joint>
  <link name="finger_master">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="2e-4"/></inertial>
  </link>
  <joint name="j_slave" type="revolute">
    <parent link="base"/><child link="finger_slave"/>
    <origin xyz="0 -0.05 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="10"/>
    <mimic joint="j_master" multiplier="-2" offset="0.1"/>
  </joint>
  <link name="finger_slave">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.2"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="2e-4"/></inertial>
  </link>
  <joint name="j_chain" type="prismatic">
    <parent link="finger_slave"/><child link="pad"/>
    <origin xyz="0.1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="2" velocity="1" effort="10"/>
    <mimic joint="j_slave" multiplier="0.5" offset="0.2"/>
  </joint>
  <link name="pad">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
</robot>

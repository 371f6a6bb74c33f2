<?xml version="1.0"?>
<robot name="bad_mimic_cycle">
  <link name="base"/>
  <joint name="j_a" type="revolute">
    <parent link="base"/><child link="la"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
    <mimic joint="j_b"/>
  </joint>
  <link name="la"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j_b" type="revolute">
    <parent link="base"/><child link="lb"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
    <mimic joint="j_a"/>
  </joint>
  <link name="lb"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>

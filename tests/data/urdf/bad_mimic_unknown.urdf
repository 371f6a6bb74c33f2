<?xml version="1.0"?>
<robot name="bad_mimic_unknown">
  <link name="base"/>
  <joint name="j_follower" type="revolute">
    <parent link="base"/><child link="l"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
    <mimic joint="j_nobody" multiplier="1" offset="0"/>
  </joint>
  <link name="l"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>

<?xml version="1.0"?>
<robot name="bad_floating">
  <link name="base"/>
  <joint name="free_flyer" type="floating"><parent link="base"/><child link="body"/></joint>
  <link name="body"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>

<?xml version="1.0"?>
<!-- Mesh paths: relative (meshes/cube.stl), package:// (hapnav_test_pkg next to this file), scaled. -->
<robot name="meshes">
  <link name="base">
    <collision><geometry><mesh filename="meshes/cube.stl"/></geometry></collision>
    <visual><geometry><mesh filename="package://hapnav_test_pkg/meshes/cube.stl"/></geometry></visual>
  </link>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
  </joint>
  <link name="arm">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision>
      <origin xyz="0 0 0.02"/>
      <geometry><mesh filename="package://hapnav_test_pkg/meshes/cube.stl" scale="2 1 0.5"/></geometry>
    </collision>
  </link>
</robot>

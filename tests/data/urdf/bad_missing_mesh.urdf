<?xml version="1.0"?>
<robot name="bad_missing_mesh">
  <link name="base">
    <collision><geometry><mesh filename="meshes/does_not_exist.stl"/></geometry></collision>
  </link>
</robot>

<?xml version="1.0"?>
<robot name="bad_malformed">
  <link name="base">
    <visual><geometry><box size="1 1 1"/></geometry>
  </link>
</robot>

<?xml version="1.0"?>
<robot name="floating_joint">
  <link name="base_link"/>
  <link name="tool_frame"/>
  <joint name="free" type="floating">
    <parent link="base_link"/><child link="tool_frame"/>
  </joint>
</robot>

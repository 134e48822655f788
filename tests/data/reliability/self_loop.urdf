<?xml version="1.0"?>
<!-- A joint whose parent is its own child: urdfdom accepts it; a loader must not walk round it forever. -->
<robot name="self_loop">
  <link name="base_link"/>
  <link name="a"/>
  <link name="tool_frame"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="a"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="loop" type="revolute">
    <parent link="tool_frame"/><child link="tool_frame"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>

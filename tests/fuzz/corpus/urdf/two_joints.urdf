<robot name="two">
  <link name="base_link"/><link name="a"/><link name="tool_frame"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="a"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="tool_frame"/>
    <origin xyz="0.2 0 0" rpy="1.5708 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="10" velocity="0.2"/></joint>
</robot>

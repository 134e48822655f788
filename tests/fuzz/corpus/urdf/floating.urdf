<robot name="floating">
  <link name="base_link"/><link name="tool_frame"/>
  <joint name="free" type="floating"><parent link="base_link"/><child link="tool_frame"/></joint>
</robot>

<?xml version="1.0"?>
<robot name="truncated">
  <link name="base_link"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>

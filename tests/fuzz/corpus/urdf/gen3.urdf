<?xml version="1.0"?>
<!--
  Kinova Gen3 7-DoF arm (no gripper), kinematics, inertials and limits only (no meshes).

  Source of the numbers: Kinova's public robot description of the Gen3 7-DoF arm (ros_kortex,
  BSD-3-Clause licence): joint origins, axes (all local z), position, velocity and effort limits, and
  the link inertials (centre of mass, mass, inertia about the centre of mass in the link frame).
  The velocity and effort limits are those of the public description (1.3963 rad/s and 39 N m on
  joints 1-4, 1.2218 rad/s and 9 N m on joints 5-7); the user guide quotes higher hard limits.

  Frames: base_link ... bracelet_link as in the public description; end_effector_link is the tool
  flange (fixed, 0.061525 m below bracelet_link, flipped about x); tool_frame is the gripper tool
  point 0.12 m further along the end-effector z axis, the point the controller regulates.

  Check (Sec. 4.1 of the paper the library implements): at q = [0, 0, 0, 53, 0, 37, 0] deg the
  origin of tool_frame is at (0.5385, -0.0249, 0.8948) m in base_link, its z axis along +x.

  The <mujoco> element is read only by MuJoCo's URDF import and keeps the fixed links as bodies.
-->
<robot name="gen3">
  <mujoco>
    <compiler fusestatic="false" discardvisual="false" autolimits="true"/>
  </mujoco>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.000648 -0.000166 0.084487" rpy="0 0 0"/>
      <mass value="1.697"/>
      <inertia ixx="0.004622" ixy="9e-6" ixz="6e-5" iyy="0.004495" iyz="9e-6" izz="0.002079"/>
    </inertial>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="-2.3e-5 -0.010364 -0.07336" rpy="0 0 0"/>
      <mass value="1.3773"/>
      <inertia ixx="0.00457" ixy="1e-6" ixz="2e-6" iyy="0.004831" iyz="0.000448" izz="0.001409"/>
    </inertial>
  </link>
  <link name="half_arm_1_link">
    <inertial>
      <origin xyz="-4.4e-5 -0.09958 -0.013278" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.011088" ixy="5e-6" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/>
    </inertial>
  </link>
  <link name="half_arm_2_link">
    <inertial>
      <origin xyz="-4.4e-5 -0.006641 -0.117892" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.010932" ixy="0" ixz="-7e-6" iyy="0.011127" iyz="0.000606" izz="0.001043"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-1.8e-5 -0.075478 -0.015006" rpy="0 0 0"/>
      <mass value="0.9302"/>
      <inertia ixx="0.008147" ixy="-1e-6" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/>
    </inertial>
  </link>
  <link name="spherical_wrist_1_link">
    <inertial>
      <origin xyz="1e-6 -0.009432 -0.063883" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001596" ixy="0" ixz="0" iyy="0.001607" iyz="0.000256" izz="0.000399"/>
    </inertial>
  </link>
  <link name="spherical_wrist_2_link">
    <inertial>
      <origin xyz="1e-6 -0.045483 -0.00965" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001641" ixy="0" ixz="0" iyy="0.00041" iyz="-0.000278" izz="0.001641"/>
    </inertial>
  </link>
  <link name="bracelet_link">
    <inertial>
      <origin xyz="-9.3e-5 0.000132 -0.022905" rpy="0 0 0"/>
      <mass value="0.364"/>
      <inertia ixx="0.000214" ixy="0" ixz="1e-6" iyy="0.000223" iyz="-2e-6" izz="0.00024"/>
    </inertial>
  </link>
  <link name="end_effector_link"/>
  <link name="tool_frame"/>
  <joint name="joint_1" type="continuous">
    <origin xyz="0 0 0.15643" rpy="3.141592653589793 0 0"/>
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 0.005375 -0.12838" rpy="1.5707963267948966 0 0"/>
    <parent link="shoulder_link"/>
    <child link="half_arm_1_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_3" type="continuous">
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <parent link="half_arm_1_link"/>
    <child link="half_arm_2_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0 0.006375 -0.21038" rpy="1.5707963267948966 0 0"/>
    <parent link="half_arm_2_link"/>
    <child link="forearm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" effort="39" velocity="1.3963"/>
  </joint>
  <joint name="joint_5" type="continuous">
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <parent link="forearm_link"/>
    <child link="spherical_wrist_1_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5707963267948966 0 0"/>
    <parent link="spherical_wrist_1_link"/>
    <child link="spherical_wrist_2_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.23" upper="2.23" effort="9" velocity="1.2218"/>
  </joint>
  <joint name="joint_7" type="continuous">
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5707963267948966 0 0"/>
    <parent link="spherical_wrist_2_link"/>
    <child link="bracelet_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
  </joint>
  <joint name="end_effector" type="fixed">
    <origin xyz="0 0 -0.061525" rpy="3.141592653589793 0 0"/>
    <parent link="bracelet_link"/>
    <child link="end_effector_link"/>
  </joint>
  <joint name="tool_frame_joint" type="fixed">
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <parent link="end_effector_link"/>
    <child link="tool_frame"/>
  </joint>
</robot>

<!--
  The grasp of the valve's rim: grasp.xml's soft weld, gripper ("tool") to the handwheel
  ("valve_wheel"), off at start, with the same gripper and the same reasons (grasp.xml): engaged by the
  harness only within vamm_grasp_tolerance of the rim's "grasp" site at the relative pose it finds,
  solref 0.01 1, no tool-wheel contact (the weld is the whole of the grip), the grip building over
  vamm_grip_closing_time 0.25 s, and slipping above vamm_grip_holding_force 235 N.
-->
<mujoco model="vamm_valve_grasp">
  <contact>
    <exclude body1="tool" body2="valve_wheel"/>
  </contact>
  <custom>
    <numeric name="vamm_grip_closing_time" data="0.25"/>
    <numeric name="vamm_grip_holding_force" data="235"/>
  </custom>
  <equality>
    <weld name="grasp" body1="tool" body2="valve_wheel" active="false" solref="0.01 1"/>
  </equality>
</mujoco>

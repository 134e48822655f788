<!--
  The grasp: a soft weld between the gripper ("tool") and the door lever, off at start. The harness
  switches it on only when the tool site is within vamm_grasp_tolerance of the lever's "grasp" site, and
  writes the relative pose it finds at that instant into eq_data (MuJoCo 2.2.2 would otherwise hold the
  relative pose of qpos0 and yank the tool there), so engaging makes no force spike.
  solref 0.01 1: 10 ms time constant (ten physics steps), critically damped, about as stiff as a
  parallel gripper's grip on a lever.
-->
<mujoco model="vamm_grasp">
  <equality>
    <weld name="grasp" body1="tool" body2="lever" active="false" solref="0.01 1"/>
  </equality>
</mujoco>

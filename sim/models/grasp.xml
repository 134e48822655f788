<!--
  The grasp: a soft weld between the gripper ("tool") and the door lever, off at start. The harness
  switches it on only when the tool site is within vamm_grasp_tolerance of the lever's "grasp" site, and
  writes the relative pose it finds at that instant into eq_data (MuJoCo 2.2.2 would otherwise hold the
  relative pose of qpos0 and yank the tool there), so engaging makes no force spike.
  solref 0.01 1: 10 ms time constant (ten physics steps), critically damped, about as stiff as a
  parallel gripper's grip on a lever.
  The weld is the whole of the grip: the finger pads' forces on the bar are its constraint forces. The
  model's fingers are rigid boxes at the closed spacing (4 mm each side of the 20 mm bar), whereas a real
  gripper approaches with its fingers open and closes them onto the bar wherever the bar sits. So the tool
  does not also collide with the lever: otherwise a bar held up to the 1 cm capture tolerance off centre
  lies in or against a finger box, and that rigid contact in parallel with the weld jammed the swing at
  about 28 deg with transients of 80-200 N. The tool still collides with the panel and the walls.
-->
<mujoco model="vamm_grasp">
  <contact>
    <exclude body1="tool" body2="lever"/>
  </contact>
  <equality>
    <weld name="grasp" body1="tool" body2="lever" active="false" solref="0.01 1"/>
  </equality>
</mujoco>

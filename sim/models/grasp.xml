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
  vamm_grip_closing_time 0.25 s: the grip does not hold at full strength the instant the weld engages; its
  strength rises from 0 to 1 along a minimum-jerk profile over this time and scales the weld's force
  (the harness scales solimp d by it, the solref time constant by its inverse and the damping ratio by
  its square root, which leaves MuJoCo's reference stiffness and damping as they are). A parallel gripper of the Robotiq 2F-85 class closes at up to
  150 mm/s, so its fingers cover the 2 cm from an open approach to the 20 mm bar in about 0.13 s and then
  squeeze; 0.25 s is that travel and the build-up of the grip force. An instant full-strength weld
  instead stops at once whatever relative motion the tool still has (a few cm/s and deg/s on arrival),
  and that showed as 10 ms spikes of 20-40 N and up to 20 N m on engagement.
  vamm_grip_holding_force 235 N: the pads hold the bar by friction, two pads at the 2F-85's largest grip
  force of 235 N with a friction coefficient of 0.5 (rubber pads on painted or brushed steel, dry: 0.5-0.8;
  the low end, as a grip is rated) carry 2 x 0.5 x 235 N. A weld force above that (times the grip's
  strength while it closes) makes the grasp slip: the harness lets the weld go. The torque is not
  limited: a grip's torque capacity depends on the pads' contact patch and the axis, which the weld does
  not model. The door experiments stay far below it (their peaks are tens of newtons).
-->
<mujoco model="vamm_grasp">
  <contact>
    <exclude body1="tool" body2="lever"/>
  </contact>
  <custom>
    <numeric name="vamm_grip_closing_time" data="0.25"/>
    <numeric name="vamm_grip_holding_force" data="235"/>
  </custom>
  <equality>
    <weld name="grasp" body1="tool" body2="lever" active="false" solref="0.01 1"/>
  </equality>
</mujoco>

<!--
  The room every scene shares: floor, light and the physics options.
  timestep 1 ms (the control rate is 1 kHz, one physics step per control cycle).
  integrator Euler (semi-implicit: joint damping implicit, actuators explicit), 40 % faster than
  "implicit" here. Explicit velocity servos are stable when h times the largest eigenvalue of M^-1 Kv
  stays under 2. The arm's armature bounds M from below (M >= diag(armature)), so that eigenvalue is at
  most max(kv / armature) = max(100 / 0.1, 20 / 0.05) = 1000 1/s: h lambda <= 1. The base servos give
  kv / m = 4000 / 50 and 300 / 3.66 kg m^2, h lambda < 0.1. (Euler with kv 50 on bare wrist links of
  armature 0.01 does diverge: 5000 1/s.) Contacts and equality constraints go through the constraint
  solver and are stable at this step.
  The floor does not collide: nothing in these scenes rests on it (the base is planar, the door hangs on
  its hinge), and every robot geom would otherwise be tested against it each step.
-->
<mujoco model="vamm_environment">
  <compiler angle="radian" autolimits="true" eulerseq="XYZ"/>
  <option timestep="0.001" integrator="Euler"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="10 10 0.1" contype="0" conaffinity="0"
          rgba="0.55 0.55 0.5 1"/>
  </worldbody>
</mujoco>

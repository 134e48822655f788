<!--
  The room every scene shares: floor, light and the physics options.
  timestep 1 ms (the control rate is 1 kHz, one physics step per control cycle); integrator implicit,
  because explicit Euler with stiff velocity servos on light wrist links diverges (REFERENCE section 2);
  floor friction 0.8 (rubber on a hard floor).
-->
<mujoco model="vamm_environment">
  <compiler angle="radian" autolimits="true" eulerseq="XYZ"/>
  <option timestep="0.001" integrator="implicit"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="10 10 0.1" friction="0.8 0.005 0.0001" contype="1" conaffinity="1"
          rgba="0.55 0.55 0.5 1"/>
  </worldbody>
</mujoco>

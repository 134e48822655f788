<mujoco model="bad attribute">
  <compiler autolimits="true"/>
  <worldbody>
    <body name="b">
      <joint name="j" type="hinge" range="1"/>
      <geom type="sphere" size="0.1"/>
    </body>
  </worldbody>
</mujoco>

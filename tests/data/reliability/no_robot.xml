<mujoco model="no robot">
  <compiler autolimits="true"/>
  <option timestep="0.001"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1"/>
  </worldbody>
</mujoco>

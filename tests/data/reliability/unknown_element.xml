<mujoco model="unknown element">
  <worldbody>
    <teleporter name="nowhere"/>
  </worldbody>
</mujoco>

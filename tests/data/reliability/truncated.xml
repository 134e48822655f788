<mujoco model="truncated">
  <worldbody>
    <body name="a">
      <geom type="box" size="0.1 0.1
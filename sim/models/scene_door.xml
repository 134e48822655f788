<!--
  Door opening: the WMM at the origin facing +x, the default door ahead (hinge at (2.2, 0.7) m, yaw -90
  deg, handle grasp point near (2.10, 0, 1.0) m) and one box obstacle on the straight path between them,
  so that the base has to side-step (the paper's phase A). Obstacle "obstacle_0": 0.30 x 0.50 m,
  0.25 m high, centre (0.95, 0, 0.125) m. The same scene is composed by vamm::sim::compose_scene from
  its default parameters.
  Keyframe "q0": the paper's initial configuration q0 = [0, 0, 0 | 0, 0, 0, 53 deg, 0, 37 deg, 0],
  door and lever closed.
-->
<mujoco model="vamm_scene_door">
  <include file="environment.xml"/>
  <include file="wmm.xml"/>
  <include file="door.xml"/>
  <include file="grasp.xml"/>
  <worldbody>
    <geom name="obstacle_0" type="box" pos="0.95 0 0.125" size="0.15 0.25 0.125" contype="1" conaffinity="1"
          rgba="0.7 0.3 0.2 1"/>
  </worldbody>
  <keyframe>
    <key name="q0" qpos="0 0 0 0 0 0 0.925024503556995 0 0.645771823237902 0 0 0"/>
  </keyframe>
</mujoco>

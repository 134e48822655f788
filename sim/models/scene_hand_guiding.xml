<!--
  Hand guiding (the paper's Sec. 4.3 one-dimensional operator experiment): the WMM alone in the room; the
  simulated operator's hand is a spring-damper attached to the tool point, applied by the harness.
  Keyframe "q0": the paper's initial configuration.
-->
<mujoco model="vamm_scene_hand_guiding">
  <include file="environment.xml"/>
  <include file="wmm.xml"/>
  <keyframe>
    <key name="q0" qpos="0 0 0 0 0 0 0.925024503556995 0 0.645771823237902 0"/>
  </keyframe>
</mujoco>

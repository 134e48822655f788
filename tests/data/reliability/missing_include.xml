<mujoco model="missing include">
  <include file="no_such_file.xml"/>
</mujoco>

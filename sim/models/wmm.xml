<!--
  Wheeled mobile manipulator (WMM): a four-wheel mecanum platform carrying a Kinova Gen3 7-DoF arm
  with a simple parallel gripper. Loads on its own (no floor); the scenes include it.

  Mobile base (numbers chosen for a custom platform of the class the paper uses; compare the
  Clearpath Ridgeback: r 0.0759 m, lx 0.319 m, ly 0.2755 m, deck 0.28 m):
    wheel radius r = 0.0762 m (6 inch wheels), half wheelbase lx = 0.25 m, half track ly = 0.24 m,
    roller angles -45, +45, -45, +45 deg (wheel 1 front-left, 2 front-right, 3 rear-right,
    4 rear-left), chassis 0.72 x 0.60 m footprint, deck (arm mount surface) 0.30 m above the floor,
    ground clearance 0.08 m, chassis mass 50 kg (frame, four hub motors, batteries), inertia of a
    uniform 0.72 x 0.60 x 0.22 m box.
  The base is planar: slide x, slide y (world axes) and hinge yaw, driven by force-limited velocity
  servos. The harness maps wheel speeds through G(q_b) (q_b' = G v_b) onto these servos, so the base
  lags and saturates physically; its pose is never written directly. Servo numbers (the wheel-speed
  loops of a mecanum base close at the motors, so the platform follows within a few hundredths of a
  second unless a force limit is reached):
    kv 4000 N s/m on x and y: bandwidth kv / m = 4000 / 59 kg = 68 rad/s (11 Hz) with the arm aboard;
    force limit 300 N: traction of four wheels at friction 0.5 under 59 kg (0.5 * 59 * 9.81 = 289 N);
    kv 300 N m s/rad on yaw: bandwidth 63 rad/s (10 Hz) for the yaw inertia of 4.77 kg m^2 at q0;
    torque limit 100 N m: 300 N acting at about 0.35 m from the centre.
  The wheels are drawn only (no collision); the chassis collides with obstacles.

  Kinova Gen3 (public description, BSD-3; joint origins, axes, limits and inertials copied from it):
    joint origins xyz/rpy in the parent link frame, all joint axes local z, continuous joints 1, 3, 5, 7,
    ranges +-2.41 (2), +-2.66 (4), +-2.23 (6) rad; velocity limits 1.3963 rad/s (1-4), 1.2218 rad/s (5-7)
    are the servo ctrlrange; effort limits 39 N m (1-4) and 9 N m (5-7) are the servo forcerange.
    Armature (rotor inertia reflected through about 100:1 harmonic gearing): 0.1 kg m^2 on joints 1-4,
    0.05 kg m^2 on joints 5-7. Velocity servos kv 100 N m s/rad (1-4) and 20 N m s/rad (5-7): with the
    joint inertias at q0 (rotor included: 0.46, 1.77, 0.46, 0.55, 0.071, 0.10, 0.051 kg m^2) the
    velocity bandwidth kv / I is 56 rad/s (joint 2, 9 Hz) to 400 rad/s, under the 1 kHz low-level loop.
    MuJoCo 2.2.2 has no gravcomp; the harness adds the arm's own model-based bias torque (gravity and
    Coriolis from its copy of the model, with that copy's errors) as a feedforward, as the Gen3's
    low-level controller does, and clamps the total to the effort limit.
    Geometry: capsules between successive joint origins (the public meshes are not used).
  Mount: arm base_link on the deck at (0.20, 0, 0.30) m in the base frame, yaw 0: the arm sits on the
  front half of the deck, facing forward.

  Tool: a parallel gripper of 0.9 kg (as a Robotiq 2F-85) fixed to the end-effector flange; palm
  cylinder 0.07 m long, two fingers 0.03 m apart closing along the tool x axis; tool point (site
  "tool") 0.12 m along the flange z axis, as in the reference tool of the Gen3 check pose.
  The wrist force/torque sensor (site "ft_sensor") sits at the flange, between bracelet and tool,
  like the paper's ATI Axia80 ground truth.
  Calibration load: body "calibration_load" at the tool point, massless and without geoms until the
  harness hangs a mass on it (Simulation::set_tool_load: its mass and centre are edited in the model).
  It hangs below the wrist sensor, which reads it as a load on the tool, and the robot's model of
  itself never has it, as a robot knows only the calibration mass it was told of.

  Collision classes: environment geoms contype 1 conaffinity 1; robot geoms contype 2 conaffinity 1,
  so the robot touches the environment but never itself.

  Custom numbers (read by the harness, so that the controller's models take them from here):
    vamm_wheel_radius, vamm_half_length, vamm_half_width: the mecanum G(q_b) (REFERENCE section 4);
    vamm_mount: x y z yaw of the arm base in the mobile-base frame; vamm_tool_length: flange to tool point.
-->
<mujoco model="vamm_wmm">
  <compiler angle="radian" autolimits="true" eulerseq="XYZ"/>

  <custom>
    <numeric name="vamm_wheel_radius" data="0.0762"/>
    <numeric name="vamm_half_length" data="0.25"/>
    <numeric name="vamm_half_width" data="0.24"/>
    <numeric name="vamm_mount" data="0.20 0 0.30 0"/>
    <numeric name="vamm_tool_length" data="0.12"/>
  </custom>

  <default>
    <default class="robot">
      <geom contype="2" conaffinity="1" rgba="0.25 0.27 0.30 1"/>
      <default class="robot_visual">
        <geom contype="0" conaffinity="0" group="1" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="gen3_large">
        <joint axis="0 0 1" armature="0.1" damping="0"/>
        <velocity kv="100" ctrlrange="-1.3963 1.3963" forcerange="-39 39"/>
        <geom type="capsule" size="0.045" rgba="0.75 0.75 0.78 1"/>
      </default>
      <default class="gen3_small">
        <joint axis="0 0 1" armature="0.05" damping="0"/>
        <velocity kv="20" ctrlrange="-1.2218 1.2218" forcerange="-9 9"/>
        <geom type="capsule" size="0.035" rgba="0.75 0.75 0.78 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="mobile_base" childclass="robot">
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <joint name="base_y" type="slide" axis="0 1 0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0.19" mass="50" diaginertia="1.702 2.362 3.660"/>
      <geom name="chassis" type="box" pos="0 0 0.19" size="0.36 0.30 0.11"/>
      <geom name="wheel_1" class="robot_visual" type="cylinder" pos="0.25 0.24 0.0762" euler="1.5708 0 0" size="0.0762 0.025"/>
      <geom name="wheel_2" class="robot_visual" type="cylinder" pos="0.25 -0.24 0.0762" euler="1.5708 0 0" size="0.0762 0.025"/>
      <geom name="wheel_3" class="robot_visual" type="cylinder" pos="-0.25 -0.24 0.0762" euler="1.5708 0 0" size="0.0762 0.025"/>
      <geom name="wheel_4" class="robot_visual" type="cylinder" pos="-0.25 0.24 0.0762" euler="1.5708 0 0" size="0.0762 0.025"/>
      <site name="base_center" pos="0 0 0" size="0.01"/>

      <body name="base_link" pos="0.20 0 0.30">
        <inertial pos="-0.000648 -0.000166 0.084487" mass="1.697" fullinertia="0.004622 0.004495 0.002079 9e-6 6e-5 9e-6"/>
        <geom class="gen3_large" fromto="0 0 0.02 0 0 0.12" size="0.05"/>
        <site name="arm_base" pos="0 0 0" size="0.01"/>

        <body name="shoulder_link" pos="0 0 0.15643" euler="3.14159265358979 0 0">
          <joint name="joint_1" class="gen3_large"/>
          <inertial pos="-2.3e-5 -0.010364 -0.07336" mass="1.3773" fullinertia="0.00457 0.004831 0.001409 1e-6 2e-6 0.000448"/>
          <geom class="gen3_large" fromto="0 0 0 0 0.005375 -0.12838"/>

          <body name="half_arm_1_link" pos="0 0.005375 -0.12838" euler="1.5707963267949 0 0">
            <joint name="joint_2" class="gen3_large" range="-2.41 2.41"/>
            <inertial pos="-4.4e-5 -0.09958 -0.013278" mass="1.1636" fullinertia="0.011088 0.001072 0.011255 5e-6 0 -0.000691"/>
            <geom class="gen3_large" fromto="0 0 0 0 -0.21038 -0.006375"/>

            <body name="half_arm_2_link" pos="0 -0.21038 -0.006375" euler="-1.5707963267949 0 0">
              <joint name="joint_3" class="gen3_large"/>
              <inertial pos="-4.4e-5 -0.006641 -0.117892" mass="1.1636" fullinertia="0.010932 0.011127 0.001043 0 -7e-6 0.000606"/>
              <geom class="gen3_large" fromto="0 0 0 0 0.006375 -0.21038"/>

              <body name="forearm_link" pos="0 0.006375 -0.21038" euler="1.5707963267949 0 0">
                <joint name="joint_4" class="gen3_large" range="-2.66 2.66"/>
                <inertial pos="-1.8e-5 -0.075478 -0.015006" mass="0.9302" fullinertia="0.008147 0.000631 0.008316 -1e-6 0 -0.0005"/>
                <geom class="gen3_large" fromto="0 0 0 0 -0.20843 -0.006375" size="0.04"/>

                <body name="spherical_wrist_1_link" pos="0 -0.20843 -0.006375" euler="-1.5707963267949 0 0">
                  <joint name="joint_5" class="gen3_small"/>
                  <inertial pos="1e-6 -0.009432 -0.063883" mass="0.6781" fullinertia="0.001596 0.001607 0.000399 0 0 0.000256"/>
                  <geom class="gen3_small" fromto="0 0 0 0 0.00017505 -0.10593"/>

                  <body name="spherical_wrist_2_link" pos="0 0.00017505 -0.10593" euler="1.5707963267949 0 0">
                    <joint name="joint_6" class="gen3_small" range="-2.23 2.23"/>
                    <inertial pos="1e-6 -0.045483 -0.00965" mass="0.6781" fullinertia="0.001641 0.00041 0.001641 0 0 -0.000278"/>
                    <geom class="gen3_small" fromto="0 0 0 0 -0.10593 -0.00017505"/>

                    <body name="bracelet_link" pos="0 -0.10593 -0.00017505" euler="-1.5707963267949 0 0">
                      <joint name="joint_7" class="gen3_small"/>
                      <inertial pos="-9.3e-5 0.000132 -0.022905" mass="0.364" fullinertia="0.000214 0.000223 0.00024 0 1e-6 -2e-6"/>
                      <geom class="gen3_small" fromto="0 0 0 0 0 -0.05"/>

                      <!-- end_effector_link (fixed): the flange, where the gripper and the wrist sensor sit. -->
                      <body name="tool" pos="0 0 -0.061525" euler="3.14159265358979 0 0">
                        <inertial pos="0 0 0.05" mass="0.9" diaginertia="0.0015 0.0015 0.0008"/>
                        <site name="ft_sensor" pos="0 0 0" size="0.012" rgba="0.9 0.6 0.1 1"/>
                        <geom name="palm" type="cylinder" pos="0 0 0.035" size="0.04 0.035" rgba="0.15 0.15 0.15 1"/>
                        <geom name="finger_1" type="box" pos="0.018 0 0.10" size="0.004 0.012 0.03" rgba="0.3 0.3 0.3 1"/>
                        <geom name="finger_2" type="box" pos="-0.018 0 0.10" size="0.004 0.012 0.03" rgba="0.3 0.3 0.3 1"/>
                        <site name="tool" pos="0 0 0.12" size="0.006" rgba="0.1 0.8 0.2 1"/>
                        <body name="calibration_load" pos="0 0 0.12"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <velocity name="base_x" joint="base_x" kv="4000" forcerange="-300 300"/>
    <velocity name="base_y" joint="base_y" kv="4000" forcerange="-300 300"/>
    <velocity name="base_yaw" joint="base_yaw" kv="300" forcerange="-100 100"/>
    <velocity name="joint_1" joint="joint_1" class="gen3_large"/>
    <velocity name="joint_2" joint="joint_2" class="gen3_large"/>
    <velocity name="joint_3" joint="joint_3" class="gen3_large"/>
    <velocity name="joint_4" joint="joint_4" class="gen3_large"/>
    <velocity name="joint_5" joint="joint_5" class="gen3_small"/>
    <velocity name="joint_6" joint="joint_6" class="gen3_small"/>
    <velocity name="joint_7" joint="joint_7" class="gen3_small"/>
  </actuator>

  <sensor>
    <force name="ft_force" site="ft_sensor"/>
    <torque name="ft_torque" site="ft_sensor"/>
  </sensor>
</mujoco>

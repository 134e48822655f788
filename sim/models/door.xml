<!--
  The default door: a hinged panel in a wall, with a spring-return lever handle and a latch. The numbers
  are those of an ordinary interior door (REFERENCE section 5: DoorGym ranges, building codes), not
  tuned to make any controller look good. Loads on its own; the scenes include it. A composed scene sets
  the hinge's and the lever's springs, damping and friction from its SceneSpec.door_dynamics, whose
  defaults are this file's (vamm::sim::DoorDynamics; a test holds the two equal).

  Frame "door_frame": its origin is the hinge axis at floor level. Local axes: x along the closed panel
  from the hinge to the free edge, y the push (opening) direction, z up. The harness may move the
  whole door by editing this body's pose (mjModel body_pos, body_quat) before the first step; by
  default it stands with the hinge at (2.2, 0.7, 0) m in the world and yaw -90 deg, so that the panel
  extends along world -y, the handle faces a robot at the origin looking along +x, and the door opens
  away from it, toward +x.

  Panel: 0.90 m wide, 2.00 m high, 0.04 m thick, 15 kg (a hollow-core interior door; DoorGym spans
  6-27 kg), 0.01 m above the floor. It lies behind the hinge axis (local y from -0.04 to 0): like the pin of
  a real butt hinge, the axis runs along the panel's edge on the face the door opens toward, so that the
  panel's hinge edge turns away from the jamb. (With the axis on the panel's mid-plane, 1 cm from the
  jamb, the far corner of the hinge edge swings into the hinge-side wall at 31 deg and stops the door.)
  Hinge "door_hinge" (z axis through the panel's hinge edge), angle 0 = closed, positive = open:
    range 0 to 1.745 rad (100 deg; the lower limit is the door stop);
    damping 2 N m s/rad (DoorGym 1-2);
    friction loss 0.5 N m (hinge pins and seal);
    closer torque 4 N m at closed plus 3 N m/rad, always closing: joint stiffness 3 N m/rad with spring
    reference -4/3 rad gives -3 (theta + 4/3) = -(4 + 3 theta). At 90 deg the closer needs
    4 + 3 * 1.571 = 8.7 N m, 10.9 N at the handle, under the 22.2 N interior opening-force limit (ADA 404.2.9).
  Lever "lever_hinge": axis normal to the panel 0.80 m from the hinge and 1.00 m above the floor, the
  lever arm pointing toward the hinge, the grasp point 0.10 m from the lever axis and 0.06 m in front of
  the panel face (0.10 m in front of the hinge axis); positive angle = handle pressed down:
    throw 0 to 0.7854 rad (45 deg, BHMA typical);
    return spring 0.5 N m preload plus 1.0 N m/rad: stiffness 1 N m/rad, spring reference -0.5 rad; it
    holds the lever up against its stop and against the lever's own weight (0.3 kg, centre of mass
    0.05 m from the axis toward the hinge: 0.15 N m when horizontal). Torque needed at the latch
    release angle: 0.5 + 0.611 - 0.12 = 0.99 N m (10 N at the grasp point), under the 3.2 N m limit of
    BHMA A156.39; damping 0.02 N m s/rad.
  Latch "latch": a joint equality holding the hinge at 0 while active (at start). The harness switches it
  off (mjModel eq_active) once the lever passes vamm_latch_release = 35 deg, and on again when the door is
  back within 0.5 deg of closed with the lever released (the bolt snaps in). Softness solref 0.005 1.
  Grasp site "grasp" on the lever bar: tool frame of a gripper holding the bar, tool z pointing into the
  door (local +y), tool x down, fingers closing vertically across the bar.
  vamm_grasp_tolerance: 0.01 m, then 0.349, 0.349 and 0.0873 rad (20, 20 and 5 deg) about the grasp
  frame's x, y and z axes: the grasp weld (wmm_door scenes) engages only when the tool site is that close
  to this site and the tool frame's turn from it (a rotation vector in this frame's axes) is within each
  bound, holding the relative pose it finds then. The bounds follow the parallel gripper's geometry:
  - about x, the closing axis, the bar merely crosses the flat pads at an angle (a cross grip): the pads
    clamp it all the same; at 20 deg the bar's line across the 24 mm wide pads moves 12 tan(20 deg) =
    4.4 mm along them, well within the 10 mm the fingers reach past the bar;
  - about y, the bar's own axis, a round bar looks the same at any angle; 20 deg keeps the finger tips,
    1 cm past the bar, well clear of the panel 6 cm behind it;
  - about z, the approach axis, the bar tilts out of the pads' plane, and closing fingers would have to
    turn the lever about its own axis to seat it: only a small misalignment (5 deg) is taken.

  Collision classes: environment geoms contype 1 conaffinity 1. The frame is static, so MuJoCo checks
  the panel against the walls (its parent filter skips bodies welded to the world): the panel clears them
  at every angle of the hinge range, whose lower limit is the stop.
-->
<mujoco model="vamm_door">
  <compiler angle="radian" autolimits="true" eulerseq="XYZ"/>

  <custom>
    <numeric name="vamm_latch_release" data="0.610865"/>
    <numeric name="vamm_latch_engage" data="0.008727"/>
    <numeric name="vamm_grasp_tolerance" data="0.01 0.349066 0.349066 0.0872665"/>
  </custom>

  <default>
    <default class="door">
      <geom contype="1" conaffinity="1" rgba="0.72 0.62 0.48 1"/>
      <default class="wall">
        <geom type="box" rgba="0.86 0.86 0.82 1"/>
      </default>
      <default class="handle">
        <geom type="capsule" size="0.01" rgba="0.8 0.8 0.85 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="door_frame" pos="2.2 0.7 0" euler="0 0 -1.5707963267949" childclass="door">
      <geom name="wall_hinge_side" class="wall" pos="-0.51 0 1.1" size="0.5 0.06 1.1"/>
      <geom name="wall_latch_side" class="wall" pos="1.42 0 1.1" size="0.5 0.06 1.1"/>
      <geom name="wall_header" class="wall" pos="0.455 0 2.11" size="0.465 0.06 0.09"/>

      <body name="door_panel">
        <joint name="door_hinge" type="hinge" axis="0 0 1" range="0 1.745" damping="2" frictionloss="0.5"
               stiffness="3" springref="-1.33333333"/>
        <geom name="panel" type="box" pos="0.45 -0.02 1.01" size="0.45 0.02 1.0" mass="15"/>

        <body name="lever" pos="0.8 -0.04 1.0">
          <joint name="lever_hinge" type="hinge" axis="0 -1 0" range="0 0.7854" damping="0.02" stiffness="1"
                 springref="-0.5"/>
          <inertial pos="-0.05 -0.05 0" mass="0.3" diaginertia="0.0003 0.0006 0.0006"/>
          <geom name="lever_rose" type="cylinder" pos="0 -0.004 0" euler="1.5707963267949 0 0" size="0.03 0.004"/>
          <geom name="lever_neck" class="handle" fromto="0 0 0 0 -0.06 0"/>
          <geom name="lever_bar" class="handle" fromto="0 -0.06 0 -0.12 -0.06 0"/>
          <site name="grasp" pos="-0.1 -0.06 0" xyaxes="0 0 -1 -1 0 0" size="0.006" rgba="0.9 0.1 0.1 1"/>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint name="latch" joint1="door_hinge" polycoef="0 0 0 0 0" solref="0.005 1"/>
  </equality>
</mujoco>

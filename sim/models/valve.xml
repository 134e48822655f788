<!--
  The default valve: a handwheel gate valve on a horizontal pipe along a wall, its stem pointing out of
  the wall toward the robot. The numbers are those of an ordinary DN50 (2 in) gate valve, not tuned to
  make any controller look good. Loads on its own; the valve-turning scene includes it and sets the
  stem's friction and damping from SceneSpec.valve_dynamics, whose defaults are this file's
  (vamm::sim::ValveDynamics; a test holds the two equal).

  Frame "valve_frame": its origin is on the floor below the hub. Local axes: x = s, the stem axis out of
  the valve (toward the robot), z up. The harness may move the whole valve by editing this body's pose
  before the first step; by default it stands at (0.85, 0, 0) m with yaw 180 deg, so that a robot at the
  origin looking along +x faces the wheel with its tool near the pre-grasp pose at the paper's q0. The library's vamm::ValveParameters default to this valve
  (hub (0.85, 0, 1.05) m, yaw pi, rim radius 0.125 m).

  Wall 0.33 m behind the hub; the pipe runs along it 0.20 m behind the hub, 1.05 m up (a valve at chest height,
  where plant layout guides put manual valves), the bonnet and stem along s.
  Wheel "valve_wheel" on hinge "valve_stem" (axis s, angle 0 = as found, positive = counter-clockwise as
  the robot sees it, the opening direction), no range: a gate valve's stem takes several turns.
    250 mm handwheel (rim centreline radius 0.125 m, rim tube 24 mm across: EN 12570 sizes a DN50 gate
    valve's wheel at 200-250 mm), three spokes, cast iron, 1.5 kg with most of it in the rim;
    running torque 1.5 N m of dry friction (packing and stem thread of a valve off its seat; a seated
    valve's breakaway torque is several times that and is not modelled: the task turns an open valve
    further) and 0.5 N m s/rad of viscous damping (grease in the thread): 12 N at the rim at rest, about
    14 N at the turn's peak rate, well within the 360 N that EN 12570 allows at a rim.
    MuJoCo's dry friction is a soft constraint, which lets a light wheel creep under a torque below it:
    at its default softness the wheel crept 0.08 rad/s at 80 % of the friction torque, a stem that would
    not hold. solreffriction 0.002 1 (the stiffest time constant the 1 ms step takes) and
    solimpfriction 0.99 0.995 bring that to 1 mrad/s, as a packed stem holds.
  Grasp site "grasp" on the rim's top: tool frame of a gripper holding the rim, tool z into the valve
  (local -x), tool x toward the hub (down), fingers closing across the rim tube (one inside the rim, one
  outside), y along the rim.
  vamm_grasp_tolerance: 0.01 m, then 0.349, 0.349 and 0.0873 rad about the grasp frame's x, y and z axes,
  with door.xml's reasons (a cross grip about the closing axis, a round tube about its own axis, only a
  small tilt out of the pads' plane).

  Collision classes: environment geoms contype 1 conaffinity 1. The stem inside the hub is visual only
  (the wheel turns on it); the bonnet stops 2 cm short of the hub.
-->
<mujoco model="vamm_valve">
  <compiler angle="radian" autolimits="true"/>

  <custom>
    <numeric name="vamm_grasp_tolerance" data="0.01 0.349066 0.349066 0.0872665"/>
  </custom>

  <default>
    <default class="valve">
      <geom contype="1" conaffinity="1" rgba="0.35 0.38 0.42 1"/>
      <default class="valve_wall">
        <geom type="box" rgba="0.86 0.86 0.82 1"/>
      </default>
      <default class="rim">
        <geom type="capsule" size="0.012" mass="0.075" rgba="0.75 0.1 0.1 1"/>
      </default>
      <default class="spoke">
        <geom type="capsule" size="0.008" mass="0.05" rgba="0.75 0.1 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="valve_frame" pos="0.85 0 0" euler="0 0 3.14159265358979" childclass="valve">
      <geom name="valve_wall" class="valve_wall" pos="-0.38 0 1.1" size="0.05 0.9 1.1"/>
      <geom name="valve_pipe" type="cylinder" pos="-0.2 0 1.05" euler="1.5707963267949 0 0" size="0.03 0.85"/>
      <geom name="valve_body" type="box" pos="-0.2 0 1.05" size="0.05 0.06 0.06"/>
      <geom name="valve_bonnet" type="cylinder" pos="-0.095 0 1.05" euler="0 1.5707963267949 0" size="0.025 0.055"/>
      <geom name="valve_stem_rod" type="cylinder" pos="-0.01 0 1.05" euler="0 1.5707963267949 0" size="0.008 0.03"
            contype="0" conaffinity="0"/>

      <body name="valve_wheel" pos="0 0 1.05">
        <joint name="valve_stem" type="hinge" axis="1 0 0" damping="0.5" frictionloss="1.5" solreffriction="0.002 1" solimpfriction="0.99 0.995 0.001"/>
        <geom name="valve_hub" type="cylinder" euler="0 1.5707963267949 0" size="0.025 0.02" mass="0.15"
              rgba="0.75 0.1 0.1 1"/>
          <geom name="spoke_0" class="spoke" fromto="0 0 0 0 0.097861 0.056500"/>
          <geom name="spoke_1" class="spoke" fromto="0 0 0 0 0.000000 -0.113000"/>
          <geom name="spoke_2" class="spoke" fromto="0 0 0 0 -0.097861 0.056500"/>
          <geom name="rim_00" class="rim" fromto="0 0.000000 0.125000 0 0.047835 0.115485"/>
          <geom name="rim_01" class="rim" fromto="0 0.047835 0.115485 0 0.088388 0.088388"/>
          <geom name="rim_02" class="rim" fromto="0 0.088388 0.088388 0 0.115485 0.047835"/>
          <geom name="rim_03" class="rim" fromto="0 0.115485 0.047835 0 0.125000 0.000000"/>
          <geom name="rim_04" class="rim" fromto="0 0.125000 0.000000 0 0.115485 -0.047835"/>
          <geom name="rim_05" class="rim" fromto="0 0.115485 -0.047835 0 0.088388 -0.088388"/>
          <geom name="rim_06" class="rim" fromto="0 0.088388 -0.088388 0 0.047835 -0.115485"/>
          <geom name="rim_07" class="rim" fromto="0 0.047835 -0.115485 0 0.000000 -0.125000"/>
          <geom name="rim_08" class="rim" fromto="0 0.000000 -0.125000 0 -0.047835 -0.115485"/>
          <geom name="rim_09" class="rim" fromto="0 -0.047835 -0.115485 0 -0.088388 -0.088388"/>
          <geom name="rim_10" class="rim" fromto="0 -0.088388 -0.088388 0 -0.115485 -0.047835"/>
          <geom name="rim_11" class="rim" fromto="0 -0.115485 -0.047835 0 -0.125000 -0.000000"/>
          <geom name="rim_12" class="rim" fromto="0 -0.125000 -0.000000 0 -0.115485 0.047835"/>
          <geom name="rim_13" class="rim" fromto="0 -0.115485 0.047835 0 -0.088388 0.088388"/>
          <geom name="rim_14" class="rim" fromto="0 -0.088388 0.088388 0 -0.047835 0.115485"/>
          <geom name="rim_15" class="rim" fromto="0 -0.047835 0.115485 0 -0.000000 0.125000"/>
        <site name="grasp" pos="0 0 0.125" xyaxes="0 0 -1 0 -1 0" size="0.006" rgba="0.9 0.1 0.1 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>

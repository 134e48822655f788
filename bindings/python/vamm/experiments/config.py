"""Parameters of the Sec. 4 experiments in simulation, one place for all of them. The paper's own values
(Sec. 4.1-4.3, Table 2, q0) are marked "paper"; everything the paper leaves open has its physical reason
beside it. None is tuned to reach the paper's numbers. ``python -m vamm.experiments --config FILE.toml``
overrides any of them (same sections and names)."""

CONFIG = {
    "common": {
        "control_period_s": 0.001,  # paper: 1 kHz velocity-level control (Gen3 low-level loop)
        # Rim speed of the mecanum wheels: 1.1 m/s is a Ridgeback-class platform's top speed.
        "wheel_rim_speed_limit_m_s": 1.1,
        # Beyond the paper: before each trial the robot calibrates its joint torque sensors' sensitivity
        # with a known load (vamm.sim.calibrate_torque_sensitivity: 2 kg on a 0.1 m bar at the tool, read
        # without and with it at five rest poses). The factory calibration leaves each sensor within 2 %
        # (the harness's TorqueSensorNoise.scale_error_max). Joint 1's axis is vertical and a weight never
        # loads it: the calibration swings it 0.3 rad each way over 2 s periods, without and with the
        # mass, and reads the mass's inertia. Over seeds 1-5 this finds every joint to within 0.11 %
        # (joint 1 without the swing keeps its error, up to 1.8 % there). Off by default, as in the
        # paper, whose robot did not.
        "calibrate_torque_sensitivity": False,
        # Periods of joint 1's swing (SensitivityCalibrationPlan.swing_cycles); 0 leaves joint 1
        # uncalibrated, for a robot with no room to sweep its arm.
        "calibration_swing_cycles": 3,
        # Beyond the paper, on: every controller keeps the Gen3's stops (the URDF limits of joints 2, 4
        # and 6; the others are continuous) as hard velocity bounds (vamm.JointPositionLimits): towards a
        # stop a joint moves at most sqrt(2 a d), d its distance to the margin, so that it can still brake
        # there. a = 2 rad/s^2 is a gentle braking rate (from the 1.4 rad/s speed limit to rest over
        # 0.49 rad in 0.7 s) that the joint servos follow closely; the 0.1 rad (6 deg) margin is a band
        # that their lag does not cross (examples/08_joint_limits.py: 3-6 mrad into a 20 mrad margin).
        # The bounds act only within 0.49 rad of a margin (0.59 rad of a stop), where sqrt(2 a d) falls
        # below the 1.3963 rad/s speed limit; the experiments' joints stay farther (their JSONs report
        # stop_distance_min_rad), so the commands are the same as without the bounds. 0 deceleration
        # turns them off.
        "joint_stop_deceleration_rad_s2": 2.0,
        "joint_stop_margin_rad": 0.1,
    },
    "tracking": {
        # Sec. 4.2: x_e^d = x_e0 + [R_e sin(pi t/10), -R_e/2 sin(pi t/5), 0, 0, 0, 0],
        # x_b^d = x_b0 + [R_b cos(pi t/10) - R_b, R_b sin(pi t/10)], two cycles (40 s).
        "duration_s": 40.0,  # paper: two cycles of the 20 s period
        "ee_tracking_gain": 40.0,  # paper: K_e = 40 I
        "base_tracking_gain": 20.0,  # paper: K_b = 20 I
        "base_rows": [0, 1],  # paper Sec. 4.1: x_b has 2 entries (x, y)
        "scenario1": {'radius_ee_m': 0.05, 'radius_base_m': 0.05},  # paper
        "scenario2": {'radius_ee_m': 0.1, 'radius_base_m': 0.1},  # paper
        # One seeded run per scenario for the table; --trials N draws N (the sensors' noise and the robot
        # model's errors differ per trial).
        "trials": 1,
        # Beyond the paper, on by default: a preferred range per arm joint (rad; None, or -inf / inf in a
        # TOML file, leaves a side free),
        # kept by a third level below the EE and base tasks (vamm.JointRangeKeeping: joint speed gain
        # times the distance back into the range). Scenario 2's base reference pulls the arm to its elbow
        # stretch (joint 4 at 0), where J_b N loses rank, and the arm leaves the stretch either way as the
        # sensors' noise decides. Bent the other way, the elbow flips through the singularity: joint 4
        # reaches its speed limit within 50 ms and the EE lags up to 0.8 mm behind. Joint 4 from
        # 0.3 rad up keeps the bend the arm starts with (0.925 rad at q0), and costs little reach: the
        # shoulder-wrist distance at 0.3 rad is about cos(0.15) = 98.9 % of the stretch's (exact for equal
        # links; the Gen3's 0.41 and 0.31 m change it by under 0.1 %). The gain, 5 1/s,
        # returns the joint with a 0.2 s time constant, slow against the servos (9 Hz and up) and fast
        # against the 20 s cycle. joint_range_gain = 0 is eq. 6 as the paper has it.
        "joint_range_lower_rad": [None, None, None, 0.3, None, None, None],
        "joint_range_upper_rad": [None, None, None, None, None, None, None],
        "joint_range_gain": 5.0,
        # How the resolution keeps the command within the joints' speed limits: "scale" (the paper's
        # eq. 6 under velocity limits, the levels scaled, the lowest first) or "saturate_in_null_space"
        # (beyond the paper, vamm.LimitHandling: a joint at its limit is held there and both tasks
        # re-solved without it).
        "limit_handling": "scale",
    },
    "hand_guiding": {
        # The hand of the core-math issue: spring-damper from the tool to an anchor moved by a minimum-jerk
        # profile (REFERENCE section 7; Figs. 9-11: contact 1.95-5.42 s, about 20 mm along x).
        "duration_s": 10.0,  # paper Fig. 9-11: 10 s
        "stiffness_n_m": 8000.0,  # a firm grip with co-contracted arm (endpoint stiffness > 5000 N/m)
        "damping_n_s_m": 60.0,
        "displacement_m": 0.02,  # paper: about 0.02 m along x
        "start_s": 1.95,  # paper Fig. 9
        "move_duration_s": 2.5,
        "release_s": 5.42,  # paper Fig. 9
        # Trial-to-trial spread, uniform in [1 - f, 1 + f] (timing: +- seconds, start and release together).
        # The issue bounds each at 10 %: a person repeating a push varies grip and stroke by that much.
        "variation": 0.1,
        "timing_variation_s": 0.1,
        "trials": 10,  # paper Table 4: ten trials
        # Rotational variant: the operator twists the tool about the world z axis by 10 deg over the same
        # timing. A hand turning a tool grips it with about 10 N m/rad (wrist stiffness under a firm grip is
        # several N m/rad to tens of N m/rad) and little damping.
        "rotation_angle_deg": 10.0,
        "rotation_axis": [0.0, 0.0, 1.0],
        "rotational_stiffness_n_m_rad": 10.0,
        "rotational_damping_n_m_s_rad": 0.2,
        # The estimate is tared in joint space at rest before the hand takes the tool (as in [estimation]),
        # the robot holding still until then; the earliest contact starts at 1.85 s.
        "tare_window_s": [0.3, 0.8],
    },
    "estimation": {
        # Sec. 4.3 / Table 3: the admittance runs with zero desired wrench and a fixed reference while the
        # operator pushes and twists the tool; the joint-torque estimate is compared with the wrist sensor.
        # The harness's default sensor model (bias, noise, one cycle delay, 5 % mass and 5 mm COM errors).
        "duration_s": 24.0,
        "trials": 4,
        # The estimate is tared (zeroed) at rest over this window, before the hand takes the tool at its
        # end: what one does with a wrist sensor or a joint-torque wrench estimate before contact, and what
        # the door trial does before the grasp. It removes the constant part of the sensor bias and of the
        # model error at q0; what stays is noise, delay and the model error's change as the arm moves.
        # The window starts after the estimator's low-pass has settled from rest (0.3 s) and ends before
        # the first push (1.0 s).
        "tare_window_s": [0.3, 0.8],
        # A sequence of pushes, each a minimum-jerk excursion of the hand's anchor and back: force
        # excursions of 10-30 N and torques of 0.3-1 N m, what an operator applies to feel the compliance.
        "push_m": 0.02,  # anchor stroke of each translational push
        "twist_deg": 8.0,  # anchor rotation of each twist
        "push_duration_s": 1.5,
        "stiffness_n_m": 1500.0,  # a relaxed hand on the tool while probing it
        "damping_n_s_m": 30.0,
        "rotational_stiffness_n_m_rad": 8.0,
        "rotational_damping_n_m_s_rad": 0.1,
        "variation": 0.1,
    },
    "door": {
        # Sec. 4.3: the door of the harness (door.xml), scenario 1 laid out as Fig. 13 (the base travels about
        # 1.15 m in x and 0.28 m in y at constant yaw around one box); scenarios 2 and 3 shift the box by
        # 0.4 m in +y each time (Fig. 15).
        "trials_per_scenario": 4,  # paper Table 5
        # The true door's resistance, overrides of vamm.sim.DoorDynamics (door.xml's interior door with a
        # closer: 4 N m at closed plus 3 N m/rad, hinge damping 2 N m s/rad and friction 0.5 N m, the
        # lever's return spring 0.5 N m plus 1 N m/rad). In a TOML file e.g. [door.dynamics]
        # closer_preload = 0.0 and closer_rate = 0.0 for a door without a closer. None by default.
        "dynamics": {},
        # Overrides of the wrench estimator's configuration (vamm.WrenchEstimatorConfig: cutoff_hz, the
        # first-order low-pass on the estimate, 20 Hz; damping_threshold 0.1 and max_damping 0.04, the
        # adaptive damping of (J^T)^+), applied on top of the trial's sensing variant. In a TOML file e.g.
        # [door.estimator] cutoff_hz = 5.0. None by default.
        "estimator": {},
        "duration_limit_s": 45.0,  # a trial that has not finished E by then counts as failed
        "obstacle_x_m": 0.7,
        "obstacle_y0_m": -0.35,  # scenario k: y0 + 0.4 k
        "obstacle_shift_m": 0.4,  # paper Fig. 15
        "obstacle_size_m": 0.3,  # "about 0.3 m" box, 0.25 m high
        "obstacle_height_m": 0.25,
        # Random variation per trial: the box stands within +-2 cm of its nominal place (it is placed by
        # hand), and the robot's map of it is exact to +-1 cm (a LiDAR's ranging error).
        "obstacle_jitter_m": 0.02,
        "obstacle_map_error_m": 0.01,
        # The estimated door the EE trajectory is planned from: hinge radius 3 cm longer and handle 2 cm lower
        # than the true door. Before grasping, the robot sees the handle: the approach targets the observed
        # bar, with a perception error of 3 mm (1 sigma) per axis, well within the gripper's 1 cm capture.
        # The hinge axis is not visible from the handle: the lever-press and swing arcs keep the planned
        # geometry, carried to the observed bar, so the +3 cm radius error stays and the admittance absorbs it.
        "hinge_radius_error_m": 0.03,
        "handle_height_error_m": -0.02,
        "perception_sigma_m": 0.003,
        # Closings of the gripper before a miss aborts the trial. A miss (the perception error beyond the 1 cm
        # capture: about 1 trial in 100 at 3 mm per axis) makes the sequencer back out to the pre-grasp
        # pose, where the robot looks at the handle again (a new sight, independent of the first, drawn
        # alike), and insert anew. 1 is the paper's single attempt. Two attempts fit duration_limit_s.
        "grasp_attempts": 2,
        # The swing the plan asks for (the target: at least 30 deg opened).
        "swing_angle_deg": 40.0,
        "base_rows": [0, 1, 2],  # paper: base orientation held constant (x, y and yaw)
        # Share of the grasp point's planar swing motion (phase E) that the base takes ("planned to follow
        # the EE's motion"). At 0.5 the arm reaches so far through the doorway that the forearm meets the
        # latch-side jamb at 33 deg of swing; 0.7 carries the arm with the handle, and the chassis front
        # still stops more than 5 cm short of the wall at the planned 40 deg.
        "base_follow_fraction": 0.7,
        # The base's stopping point is shifted this far toward the hinge side of the handle: with the base
        # straight in front of the handle the forearm passes within millimetres of the latch-side jamb and
        # meets it at 27-33 deg of swing in half of the trials. 0.175 m is where the plan's kinematic dry
        # run (door.rollout, examples/07_door_base_stop.py) finds the arm best conditioned at the handle
        # (least sigma_min of its Jacobian over D-E 0.092-0.098, against 0.061-0.065 at 0.10 m), so that joint
        # torque errors reach the wrench estimate least amplified. Before the start tare (tare_at_start)
        # the trials there diverged from the dry run, and 2 in 60 went unstable; with it, none in 120.
        "base_hinge_offset_m": 0.175,
        "ee_tracking_gain": 40.0,  # paper Sec. 4.2
        "base_tracking_gain": 20.0,
        # The estimate is tared in joint space at rest at the pre-grasp pose, before the insertion. With
        # tare_at_start it is also tared over the trial's first 0.15 s at the start pose, as a robot zeroes
        # its torque sensing before it moves; false runs A and B's approach on the sensors' offsets.
        "tare_at_start": True,
        "success_door_angle_deg": 30.0,
        # The grip's holding force (N) above which the grasp slips (Simulation.grip_holding_force); None
        # keeps grasp.xml's 235 N, two pads of a 2F-85 at its largest grip and friction 0.5. A lower value
        # studies a weaker grip: a slip fails the trial.
        "grip_holding_force_n": None,
        # Beyond the paper, off by default (its arcs stay the plan's): re-planning the swing online. Through
        # E the robot fits the hinge to the lever axis point its held tool implies (vamm.SwingReplanner:
        # vamm.HingeEstimator on Door.lever_axis_point_held) and, once the fit is ready, re-plans the rest
        # of the swing about the door re-anchored there (vamm.door_about_hinge), blended in by minimum jerk
        # over replan_blend_s. The blend must be slow against the held tool's contact mode (the admittance's
        # mass against the stiff grasp, about 1 Hz): for the fixed law's scenario 1 trial 0 of seed 1, a
        # 0.5 s blend rang it to a peak torque of 2.8 N m and 1 s to 0.87, where 2 and 4 s leave 0.72 N m.
        "replan_swing": False,
        "replan_blend_s": 2.0,
        # Beyond the paper, on by default: letting the lever go once the latch has, as a person does
        # (vamm.LeverReleaseParameters; over the ten-seed sweep it lowers the variable law's peak D-E
        # torque in 115 of 120 trials). false is the paper's plan, the lever held at its throw through E,
        # under which the README's studies marked so were measured. The press stops when the latch lets
        # go, decelerating over lever_release_stop_s; once the door reference has opened
        # lever_release_clear_deg (2 deg, 28 mm at the latch edge of this 0.8 m handle: a latch bolt's
        # pocket in its strike is some 15 mm deep along the swing) the lever turns back by minimum jerk
        # over lever_release_return_s to lever_release_rest_rad, short of its upper stop, which a reference
        # at the stop itself would press the bar into wherever the plan's geometry is off by a millimetre.
        "lever_release": True,
        "lever_release_stop_s": 0.3,
        "lever_release_clear_deg": 2.0,
        "lever_release_rest_rad": 0.25,
        "lever_release_return_s": 1.5,
        # Beyond the paper, off by default (gain 0: eq. 6's two levels): a third priority level that moves
        # the arm within the null space of the EE and base tasks up the gradient of its log-manipulability
        # (vamm.ArmConditioning), away from the postures where the wrench estimate is least accurate.
        # v_0 = gain dm/dq in rad/s; the damping lambda of m keeps it bounded at a singularity.
        "arm_conditioning_gain": 0.0,
        "arm_conditioning_damping": 0.02,
        # Oscillation of the force in D-E: peak-to-peak of the part above 2 Hz (paper: below 5 N, 0.2 N m).
        "oscillation_cutoff_hz": 2.0,
        # Overrides of each law's paper parameters (Sec. 4.3, Table 2) per law name, nested as
        # door.law_parameters takes them; in a TOML file e.g. [door.admittance.variable.rotational]
        # b_min = 2.5. None by default: the paper's laws.
        "admittance": {},
    },
    "valve": {
        # Beyond the paper: turning the harness's handwheel (valve.xml, a DN50 gate valve's 250 mm wheel)
        # open by a quarter turn, the controller on the joint-torque estimate as in every experiment.
        "trials": 4,
        "turn_deg": 90.0,  # a quarter turn on one grasp (one grasp turns at most half a revolution)
        "turn_duration_s": 6.0,  # 15 deg/s: 33 mm/s at the rim, a deliberate hand's pace
        # Before the turn: at rest for the tare, the free move from q0 to the pre-grasp pose 0.1 m off the
        # rim (minimum jerk), the insertion (ValveTrajectoryParameters: 2 s), then the grip's 0.25 s
        # closing and a settle; after it, a hold at the turned pose.
        "rest_s": 1.0,
        "approach_s": 1.5,
        "settle_s": 0.5,
        "hold_s": 1.0,
        "tare_window_s": [0.3, 0.8],  # as [hand_guiding]: after the estimator's low-pass settles from rest
        # The base holds its pose while the arm turns the wheel.
        "base_rows": [0, 1, 2],
        # Per trial, uniform: the valve's running friction (valve.xml's 1.5 N m, 12 N at the rim, +-1/3:
        # packing tightness and stem grease vary that much between valves of one size), and how much too
        # large the robot's estimate of the rim radius is: 1-3 cm, a wheel size off by one step (EN 12570's
        # 250 mm against 280-300 mm) when the radius is read from a distance. The hub is placed so that the
        # seen grasp point is right; the planned circle then leaves the true one by sqrt(2) times the
        # error at a quarter turn.
        "friction_range_nm": [1.0, 2.0],
        "radius_error_range_m": [0.01, 0.03],
        # The grip's holding force (N), as [door]'s: None keeps valve_grasp.xml's 235 N.
        "grip_holding_force_n": None,
        # Success: the grasp kept and at least this share of the planned turn reached.
        "success_turn_fraction": 0.8,
    },
}

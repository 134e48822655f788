"""The door trial in C++ (vamm.sim.run_door_trial) against the Python one (vamm.experiments.door.trial):
two independent implementations of the same sequencer loop (phases A-E, the perception carry during B,
the tare, the gripper closing in C) on the same seed and layout must reach the same verdict, door angle and
peak forces; and the C++ trial meets Table 5's success criteria on its own log. A trial whose first sight of
the handle is beyond the gripper's capture retries the grasp from a new sight, in both, the same way."""

import copy
import time

import numpy as np
import pytest

import vamm
import vamm.sim as vsim
from vamm.experiments import common, door
from vamm.experiments import config as experiment_config

SEED = 7
INDEX = 0  # scenario 1
LAW = "variable"

# Agreement bounds. The two loops run the same equations in the same order; they differ only in the
# floating-point summation order of fixed- and dynamic-size Eigen products (the Python controller's chain
# has a dynamic size, the C++ one a fixed one), and with the gripper closing at rest in C no event
# depends on a tolerance test at speed: measured, door angle and peaks agree to 1e-11. The bounds are
# far above that and far below what a logic difference makes (a phase, the tare or the perception blend
# off by one cycle moves them by more than 1e-4): door angle 1e-6 rad, peak force and torque of the
# door manipulation (phases D-E) 1e-5 relative, the trial's length within half a cycle.
DOOR_ANGLE_TOLERANCE_RAD = 1e-6
PEAK_RELATIVE_TOLERANCE = 1e-5
DURATION_TOLERANCE_S = 0.0005


def cpp_config(cfg, index, seed, law):
    """The C++ trial's configuration and scene from the experiment's configuration, with the random
    draws door.trial() makes from the same seed, in the same order (box, map, then perception)."""
    dc = cfg["door"]
    assert dc["base_rows"] == [0, 1, 2], "the C++ trial holds x, y and theta of the base"
    rng = np.random.default_rng(seed)
    true_box, mapped_box = door.layout(cfg, index, rng)
    planned = door.estimated_door_parameters(cfg)
    planned_grasp = vamm.Door(planned).grasp_position(0.0, 0.0)
    true_grasp, sigma = vamm.Door().grasp_position(0.0, 0.0), dc["perception_sigma_m"]
    # A sight of the handle before each grasp attempt.
    offsets = [true_grasp + rng.normal(0.0, sigma, 3) - planned_grasp for _ in range(dc["grasp_attempts"])]
    size = dc["obstacle_size_m"]
    config = vsim.DoorTrialConfig()
    config.planned_door = planned
    config.perception_offset = offsets[0]
    config.later_perception_offsets = offsets[1:]
    config.mapped_obstacles = [vamm.GroundBox(mapped_box, [size / 2.0, size / 2.0])]
    sequencer = vamm.DoorSequencerParameters()
    trajectory = sequencer.trajectory
    trajectory.swing_angle = np.radians(dc["swing_angle_deg"])
    sequencer.trajectory = trajectory
    sequencer.base_follow_fraction = dc["base_follow_fraction"]
    sequencer.grasp_attempts = dc["grasp_attempts"]
    sequencer.lever_release = door.lever_release(dc)
    config.sequencer = sequencer
    config.law = {"fixed": vsim.DoorTrialLaw.FIXED, "variable": vsim.DoorTrialLaw.VARIABLE,
                  "energy_tank": vsim.DoorTrialLaw.TANK}[law]
    config.ee_tracking_gain = dc["ee_tracking_gain"]
    config.base_tracking_gain = dc["base_tracking_gain"]
    config.arm_conditioning = door.arm_conditioning(dc)
    config.joint_limits = common.joint_limits(cfg)
    config.wheel_rim_speed_limit = cfg["common"]["wheel_rim_speed_limit_m_s"]
    config.base_hinge_offset = dc["base_hinge_offset_m"]
    config.grasp_in_phase_c = True  # door.trial() closes the gripper in C, at rest
    config.tare_at_start = dc["tare_at_start"]
    config.duration_limit = dc["duration_limit_s"]
    config.success_door_angle = np.radians(dc["success_door_angle_deg"])
    config.replan_swing = dc["replan_swing"]
    replan = config.replan
    replan.blend_duration = dc["replan_blend_s"]
    config.replan = replan
    scene = vsim.SceneSpec.door_opening()
    scene.obstacles = [vsim.BoxObstacle(x=true_box[0], y=true_box[1], yaw=0.0, length=size, width=size,
                                        height=dc["obstacle_height_m"])]
    return config, scene


def as_door_log(result, cfg):
    """The C++ log under door.py's keys, so that door.metrics() measures both trials the same way.
    A C++ row holds the state after cycle k's step and cycle k's phase and reference; a door.py row holds
    the state cycle k decides on, its phase and reference. The state after step k is what cycle k + 1
    decides on, so each C++ row takes the next cycle's phase and reference, the last one none (phase 0:
    the trial ended on that state): phase-wise means then cover the same states in both."""
    column = lambda a: np.asarray(a, dtype=float).reshape(-1, 1)  # noqa: E731
    true_door = vamm.Door()  # the harness's default door, the true one of both trials
    planned = vamm.Door(door.estimated_door_parameters(cfg))
    phase = np.asarray(result["phase"], dtype=float)
    phase = np.append(phase[1:], 0.0)
    settled = np.append(np.asarray(result["lever_settled"], dtype=float)[1:], 0.0)
    reference = np.vstack([result["reference_pose"][1:], result["reference_pose"][-1:]])
    held = lambda poses: np.array([planned.lever_axis_point_held(row[:3], row[3:]) for row in poses])  # noqa: E731
    return {"t": column(result["time"]), "phase": column(phase),
            "base_ref": result["base_reference"], "base": result["q"][:, :3],
            "true": result["true_wrench"], "estimated": result["estimated_wrench"],
            "door": column(result["door_angle"]), "clearance": column(result["clearance"]),
            "ee": result["tool_pose"][:, :3], "lever": column(result["lever_angle"]),
            "lever_axis": np.array([np.ravel(true_door.lever_axis(a)) for a in np.ravel(result["door_angle"])]),
            "hinge": np.asarray(true_door.hinge_position), "q": result["q"],
            "tool_length": np.array([result["tool_length"]]), "ee_ref": reference[:, :3],
            "lever_point": held(result["tool_pose"]), "ref_lever_point": held(reference),
            "replan_door": np.array([result["replan_door_angle"]]), "lever_settled": column(settled)}


def both_trials(cfg, seed):
    config, scene = cpp_config(cfg, INDEX, seed, LAW)
    sim = vsim.load(scene, seed=seed)
    begin = time.perf_counter()
    cpp = vsim.run_door_trial(sim, config)
    cpp["wall_s"] = time.perf_counter() - begin
    cpp["tool_length"] = sim.geometry.tool_length  # the arm's tool point, for door.metrics
    python = door.trial({"config": cfg, "index": INDEX, "law": LAW, "seed": seed, "name": "scenario1",
                         "trial": 0})
    return cfg, cpp, python


@pytest.fixture(scope="module")
def trials():
    return both_trials(experiment_config.CONFIG, SEED)


# `python -m vamm.experiments door --seed 10`, scenario 1, trial 0: its first sight of the handle is
# 10.8 mm off, beyond the gripper's 1 cm capture, and its second 4.2 mm.
MISS_SEED = common.trial_seeds(10, "door", 16)[0]


@pytest.fixture(scope="module")
def retried_trials():
    """The trial that misses its first grasp, with the swing re-planned online (door.replan_swing), so
    that both loops also re-plan alike, from the second sight of the handle."""
    cfg = copy.deepcopy(experiment_config.CONFIG)
    cfg["door"]["replan_swing"] = True
    return both_trials(cfg, MISS_SEED)


def phase_order(phases):
    phases = [int(p) for p in np.ravel(phases)]
    return [p for k, p in enumerate(phases) if k == 0 or p != phases[k - 1]]


def test_the_cpp_trial_meets_the_success_criteria(trials):
    cfg, cpp, python = trials
    assert cpp["status"] == vamm.Status.OK and not cpp["diverged"], cpp["message"]
    assert cpp["final_phase"] == vamm.DoorPhase.DONE
    phase = cpp["phase"].astype(int)
    assert np.all(np.diff(phase) >= 0) and set(phase) == {1, 2, 3, 4, 5}  # A-E, in order
    assert cpp["grasped"].max() == 1.0  # the weld engaged
    assert cpp["latched"].min() == 0.0  # the latch let go
    assert cpp["door_angle"].max() >= np.radians(cfg["door"]["success_door_angle_deg"])
    assert cpp["clearance"].min() > 0.0  # the base never touched the box
    assert cpp["grasped_seen"] and cpp["latch_released"] and cpp["success"]
    assert not cpp["grasp_slipped"] and not python["metrics"]["grasp_slipped"]  # far below the 235 N grip
    assert cpp["grasp_attempts"] == 1  # the first closing engaged
    # Once engaged, the grasp holds to the end: the door was pushed open by the lever held in the gripper.
    grasped = cpp["grasped"] == 1.0
    assert np.all(np.diff(grasped.astype(int)) >= 0)


def test_the_cpp_trial_times_its_loop_within_the_calls_own_time(trials):
    _, cpp, _ = trials
    parts = [cpp[f"loop_{part}_s"] for part in ("reference", "controller", "physics", "logging")]
    assert all(part > 0.0 for part in parts)
    assert sum(parts) <= cpp["wall_s"]  # timed inside the call, they cannot add up to more than it took


def test_cpp_and_python_door_trials_agree(trials):
    cfg, cpp, python = trials
    cpp_metrics = door.metrics(as_door_log(cpp, cfg), cfg)
    py_metrics = python["metrics"]
    assert python["success"] and cpp["success"]
    assert abs(cpp_metrics["door_angle_rad"] - py_metrics["door_angle_rad"]) < DOOR_ANGLE_TOLERANCE_RAD
    for key in ("peak_ee_force_n", "peak_ee_torque_nm", "push_force_tangential_n",
                "push_torque_lever_axis_nm", "min_arm_sigma_de"):
        assert cpp_metrics[key] == pytest.approx(py_metrics[key], rel=PEAK_RELATIVE_TOLERANCE), key
    assert abs(cpp_metrics["duration_s"] - py_metrics["duration_s"]) < DURATION_TOLERANCE_S
    # The same plan: both base paths pass the same waypoints (the same mapped box, the same start).
    np.testing.assert_allclose(cpp["planned_path"], python["log"]["planned_path"], atol=1e-12)
    # And the same tare: the mean residual over the same 0.15 s at rest, the same noise stream.
    np.testing.assert_allclose(cpp["torque_offset"], python["log"]["torque_offset"], atol=1e-9)
    assert np.abs(cpp["torque_offset"]).max() > 0.01  # the sensors' offsets were there to tare


def test_a_bad_door_trial_configuration_is_refused_naming_the_field():
    config = vsim.DoorTrialConfig.paper()
    sim = vsim.load("door", seed=1)
    config.duration_limit = -2.0
    with pytest.raises(ValueError, match="duration_limit = -2"):
        vsim.run_door_trial(sim, config)
    config = vsim.DoorTrialConfig.paper()
    config.mapped_obstacles = [vamm.GroundBox([0.0, 0.0], [0.15, 0.15])]  # on the robot's start
    with pytest.raises(ValueError, match="mapped_obstacles"):
        vsim.run_door_trial(sim, config)
    config = vsim.DoorTrialConfig.paper()
    config.joint_limits = vamm.JointPositionLimits(deceleration=2.0, margin=3.0)  # joint 6: 4.46 rad
    with pytest.raises(ValueError, match="joint_limits.margin = 3"):
        vsim.run_door_trial(sim, config)
    config = vsim.DoorTrialConfig.paper()
    config.tare_duration = float("nan")
    with pytest.raises(ValueError, match="tare_duration"):
        config.validate()


def test_a_missed_grasp_is_retried_from_a_new_sight_of_the_handle(retried_trials):
    cfg, cpp, python = retried_trials
    log = python["log"]
    phase, distance = log["phase"].ravel().astype(int), log["grasp_error"][:, 0]
    # A B C, back to B (back out, look again, insert), C, D, E; '-' on the last row, Done.
    assert phase_order(phase) == [1, 2, 3, 2, 3, 4, 5, 0]
    assert python["success"] and python["metrics"]["final_phase"] == "done"
    assert python["metrics"]["grasp_attempts"] == 2
    # The scene's own grasp distance: beyond the 1 cm capture (sim/models/door.xml) through the first C,
    # within it when the second C engaged the weld.
    first_c = np.flatnonzero(phase == 3)
    second_b = first_c[np.flatnonzero(np.diff(first_c) > 1)[0]]
    assert distance[first_c[0]:second_b + 1].min() > 0.01
    assert distance[-1] < 0.01
    # The C++ trial, given the same sights, retries the same way and agrees with the Python one.
    assert cpp["success"] and phase_order(cpp["phase"]) == [1, 2, 3, 2, 3, 4, 5] and cpp["grasp_attempts"] == 2
    cpp_metrics = door.metrics(as_door_log(cpp, cfg), cfg)
    py_metrics = python["metrics"]
    assert abs(cpp_metrics["door_angle_rad"] - py_metrics["door_angle_rad"]) < DOOR_ANGLE_TOLERANCE_RAD
    assert cpp_metrics["peak_ee_force_n"] == pytest.approx(py_metrics["peak_ee_force_n"],
                                                           rel=PEAK_RELATIVE_TOLERANCE)
    assert abs(cpp_metrics["duration_s"] - py_metrics["duration_s"]) < DURATION_TOLERANCE_S
    # Both re-planned the swing at the same cycle, and so end at the same reference.
    assert cpp["replanned"] and np.isfinite(python["log"]["replan_door"][0])
    assert cpp["replan_door_angle"] == pytest.approx(python["log"]["replan_door"][0], abs=1e-9)
    key = "push_reference_radial_gap_end_mm"
    assert cpp_metrics[key] == pytest.approx(py_metrics[key], abs=1e-3)
    # The lever settles on the same cycle in both (lever_settled in either log), so both fit alike.
    for key in ("push_lever_settled_door_deg", "push_hinge_ready_door_deg"):
        assert cpp_metrics[key] == pytest.approx(py_metrics[key], abs=1e-6), key


def test_the_online_replan_puts_the_reference_on_the_held_point_path(trials, retried_trials):
    """Re-planned about the hinge fitted to the lever axis point the held tool implies, the swing's
    reference stays on the path that point really travels: at the end of E the lever axis point the
    reference implies lies within 2 mm (radially, about the true hinge axis) of the one the tool implies.
    Planned about the estimate, the gap there is the perception's and the grasp's millimetres plus the
    plan's drift (3 cm of hinge radius: 5 mm outward at 40 deg), in either sense."""
    _, _, planned = trials
    _, _, replanned = retried_trials
    assert not np.isfinite(planned["metrics"]["push_replan_door_deg"])
    assert abs(replanned["metrics"]["push_reference_radial_gap_end_mm"]) < 2.0
    # The fit on the lever axis point (no spiral from the turning lever), over the cycles once the lever
    # has settled, is ready at the estimator's 15 deg arc from there, closer to the true hinge than the
    # 5 mm its readiness asks of the standard error; the re-plan takes it on that cycle, the door
    # reference then within a degree of the door.
    m = replanned["metrics"]
    # (The estimator's arc is about its fitted centre, the door's angle about the true hinge: 14.5.)
    assert 14.5 <= m["push_hinge_ready_door_deg"] - m["push_lever_settled_door_deg"] < 17.0
    assert m["push_replan_door_deg"] == pytest.approx(m["push_hinge_ready_door_deg"], abs=1.0)
    assert m["push_hinge_ready_error_mm"] < 5.0


def test_the_arm_conditioning_level_raises_sigma_min_alike_in_both_trials(trials):
    """door.arm_conditioning_gain (vamm.ArmConditioning) reaches the controller in both loops alike, and
    the level raises the arm's least sigma_min over D-E above the plain trial's (0.094 -> 0.097 in this
    trial; 0.100 -> 0.108 in the README's seed 1 trial 0)."""
    cfg = copy.deepcopy(experiment_config.CONFIG)
    cfg["door"]["arm_conditioning_gain"] = 2.0
    _, cpp, python = both_trials(cfg, SEED)
    cpp_metrics = door.metrics(as_door_log(cpp, cfg), cfg)
    assert python["success"] and cpp["success"]
    assert cpp_metrics["min_arm_sigma_de"] == pytest.approx(python["metrics"]["min_arm_sigma_de"],
                                                            rel=PEAK_RELATIVE_TOLERANCE)
    assert python["metrics"]["min_arm_sigma_de"] > 1.02 * trials[2]["metrics"]["min_arm_sigma_de"]


def test_the_lever_release_lets_the_lever_go_alike_in_both_trials(trials):
    """door.lever_release (vamm.LeverReleaseParameters, on by default) reaches the sequencer in both loops
    alike. Against the lever held at its throw through E (lever_release false, the paper's plan), the
    lever ends E near the release's 0.25 rad rest instead of past 0.6 rad, and the mean torque the tool
    holds about the lever axis in E falls with the spring (0.53 -> 0.36 N m in this trial), without the
    trial failing or the two loops parting."""
    cfg, cpp, python = trials
    assert cfg["door"]["lever_release"]
    cpp_metrics = door.metrics(as_door_log(cpp, cfg), cfg)
    assert python["success"] and cpp["success"]
    for key in ("peak_ee_torque_nm", "push_torque_lever_axis_nm"):
        assert cpp_metrics[key] == pytest.approx(python["metrics"][key], rel=PEAK_RELATIVE_TOLERANCE), key
    held_cfg = copy.deepcopy(cfg)
    held_cfg["door"]["lever_release"] = False
    held = door.trial({"config": held_cfg, "index": INDEX, "law": LAW, "seed": SEED, "name": "scenario1",
                       "trial": 0})
    assert held["success"]
    assert held["log"]["lever"][-1, 0] > 0.6
    assert python["log"]["lever"][-1, 0] < 0.35
    released = python["metrics"]["push_torque_lever_axis_nm"]
    assert released < 0.8 * held["metrics"]["push_torque_lever_axis_nm"]


def test_with_a_single_grasp_attempt_the_miss_aborts_the_trial():
    cfg = copy.deepcopy(experiment_config.CONFIG)
    cfg["door"]["grasp_attempts"] = 1  # the paper's single attempt
    python = door.trial({"config": cfg, "index": INDEX, "law": LAW, "seed": MISS_SEED, "name": "scenario1",
                         "trial": 0})
    assert not python["success"] and not python["metrics"]["grasped"]
    assert python["metrics"]["final_phase"] == "aborted"
    assert phase_order(python["log"]["phase"]) == [1, 2, 3, 0]


def test_the_start_tare_zeroes_the_free_tool_estimate_through_phase_a():
    """Phase A, nothing touching the tool: the scene's true wrench is zero, so the estimate's torque is
    all error. Untared the sensors' offsets read as a torque; tared over the first 0.15 s they are gone
    at every later pose (measured 0.19 and 0.06 N m RMS; Table 3's tared estimate has up to 0.063)."""
    def torque_error_in_a(tare_at_start):
        config = vsim.DoorTrialConfig.paper()
        config.tare_at_start = tare_at_start
        config.duration_limit = 8.0  # all of it in A
        scene = vsim.door_trial_scene([0.7, -0.35], 0.3)  # the box where the paper configuration maps it
        result = vsim.run_door_trial(vsim.load(scene, seed=3), config)
        rows = (np.asarray(result["time"]) >= 2 * config.tare_duration) & (
            np.asarray(result["phase"]) == int(vamm.DoorPhase.AVOID))
        assert rows.sum() > 5000
        true, estimated = result["true_wrench"][rows], result["estimated_wrench"][rows]
        assert np.abs(true).max() == 0.0
        return np.sqrt(np.mean(np.sum((estimated - true)[:, 3:] ** 2, axis=1)))

    untared, tared = torque_error_in_a(False), torque_error_in_a(True)
    assert tared < 0.5 * untared
    assert tared < 0.1


def test_a_grip_too_weak_for_the_push_slips_and_fails_the_trial():
    cfg = copy.deepcopy(experiment_config.CONFIG)
    cfg["door"]["grip_holding_force_n"] = 3.0  # the weld carries 9-10 N through D-E
    python = door.trial({"config": cfg, "index": INDEX, "law": LAW, "seed": SEED, "name": "scenario1",
                         "trial": 0})
    assert python["metrics"]["grasped"] and python["metrics"]["grasp_slipped"]
    assert not python["success"]
    held = np.flatnonzero(python["log"]["grasp"].any(axis=1))  # the weld's wrench: nonzero while it holds
    assert held.size and np.all(np.diff(held) == 1)  # held once, then let go for good
    assert held[-1] < len(python["log"]["t"]) - 1

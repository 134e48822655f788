"""Door model, door trajectory, base path and door sequencer through the Python bindings, each checked
against an independent reference: the door model's numbers, rotations computed here with numpy,
finite differences, and distances between rectangles computed here."""

import math

import numpy as np
import pytest

import vamm
from rotations import rotation_matrix

TOOL_Q0 = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


def rz(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_vector(r):
    """Rotation vector of a rotation matrix (angle below pi)."""
    angle = math.acos(max(-1.0, min(1.0, (np.trace(r) - 1) / 2)))
    if angle < 1e-12:
        return np.zeros(3)
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) / (2 * math.sin(angle))
    return angle * axis


def test_default_door_matches_the_door_model():
    door = vamm.Door()
    position, wxyz = door.grasp_pose(0.0, 0.0)
    np.testing.assert_allclose(position, [2.10, 0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(rotation_matrix(wxyz), TOOL_Q0, atol=1e-12)
    np.testing.assert_allclose(door.push_direction(), [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(door.hinge_axis, [0, 0, 1], atol=1e-12)


def test_the_hinge_estimator_finds_the_hinge_from_the_swung_grasp_point():
    door = vamm.Door()
    estimator = vamm.HingeEstimator()
    for angle in np.linspace(0.0, 0.7, 120):  # the lever held at 0.6 rad while the door swings 40 degrees
        assert estimator.add(np.asarray(door.grasp_position(0.6, angle))[:2]) == vamm.Status.OK
    assert estimator.ready
    np.testing.assert_allclose(estimator.center, np.asarray(door.hinge_position)[:2], atol=1e-9)
    radius = np.linalg.norm((np.asarray(door.grasp_position(0.6, 0.0)) - door.hinge_position)[:2])
    assert estimator.radius == pytest.approx(radius, rel=1e-9)
    assert estimator.arc == pytest.approx(0.7, rel=1e-9)
    assert estimator.center_error < 1e-6 and estimator.rms_distance < 1e-7
    center = np.array(estimator.center)
    assert estimator.add([float("nan"), 0.0]) == vamm.Status.NON_FINITE_INPUT
    np.testing.assert_array_equal(estimator.center, center)  # the bad sample changed nothing
    # A path too short to tell a circle from a line: 2 degrees of swing.
    short = vamm.HingeEstimator()
    for angle in np.linspace(0.0, np.radians(2.0), 20):
        short.add(np.asarray(door.grasp_position(0.6, angle))[:2])
    assert not short.ready
    config = vamm.HingeEstimatorConfig()
    config.min_arc = -1.0
    with pytest.raises(ValueError, match="min_arc"):
        vamm.HingeEstimator(config)


def test_press_and_swing_arcs_against_rotations_computed_here():
    door = vamm.Door()
    hinge = door.hinge_position
    axis_point, axis = door.lever_axis_point(), door.lever_axis()
    closed = door.grasp_position(0.0, 0.0)
    for phi in np.linspace(0, math.pi / 4, 10):
        p = door.grasp_position(phi, 0.0)
        d = p - axis_point
        assert np.linalg.norm(d - d.dot(axis) * axis) == pytest.approx(0.1, abs=1e-12)
    assert door.grasp_position(math.pi / 4, 0.0)[2] == pytest.approx(1.0 - 0.1 * math.sin(math.pi / 4), abs=1e-12)
    held = door.grasp_position(math.pi / 4, 0.0)
    for theta in np.linspace(0, 1.2, 10):
        np.testing.assert_allclose(door.grasp_position(math.pi / 4, theta), hinge + rz(theta) @ (held - hinge),
                                   atol=1e-12)
    assert np.linalg.norm(closed - held) > 0.05


def test_trajectory_twists_are_finite_differences():
    trajectory = vamm.DoorTrajectory(vamm.Door())
    h = 1e-6
    press = trajectory.parameters.press_duration
    for press_elapsed, swing_elapsed in [(1.0, -1.0), (2.2, -1.0), (press + 2.0, 2.0), (2.5, 0.4)]:
        p1, q1, _ = trajectory.door_arc(press_elapsed + h, swing_elapsed + h if swing_elapsed > 0 else -1.0)
        p0, q0, _ = trajectory.door_arc(press_elapsed - h, swing_elapsed - h if swing_elapsed > 0 else -1.0)
        _, _, twist = trajectory.door_arc(press_elapsed, swing_elapsed)
        np.testing.assert_allclose(twist[:3], (p1 - p0) / (2 * h), atol=1e-7)
        omega = rotation_vector(rotation_matrix(q1) @ rotation_matrix(q0).T) / (2 * h)
        np.testing.assert_allclose(twist[3:], omega, atol=1e-6)
    position, _, twist = trajectory.door_arc(press, -1.0)
    np.testing.assert_allclose(position, vamm.Door().grasp_position(math.pi / 4, 0.0), atol=1e-12)
    assert np.linalg.norm(twist) == 0.0
    with pytest.raises(ValueError):
        trajectory.door_arc(float("nan"))
    bad = vamm.DoorTrajectoryParameters()
    bad.swing_angle = 2.0
    with pytest.raises(ValueError, match="swing_angle"):
        vamm.DoorTrajectory(vamm.Door(), bad)


def rectangle_gap(c1, h1, c2, h2):
    gap = np.maximum(0.0, np.abs(np.asarray(c1) - np.asarray(c2)) - np.asarray(h1) - np.asarray(h2))
    return float(np.hypot(*gap))


@pytest.mark.parametrize("obstacle_y", [-0.35, 0.05, 0.45])
def test_base_path_keeps_the_margin_in_the_three_scenarios(obstacle_y):
    path = vamm.BasePath()
    box = vamm.GroundBox([0.8, obstacle_y], [0.15, 0.15])
    assert path.add_obstacle(box) == vamm.PlanStatus.OK
    assert path.plan([0.0, 0.0], [1.6, 0.28]) == vamm.PlanStatus.OK
    margin = path.parameters.clearance_margin
    half = path.parameters.footprint_half_extents
    times = np.arange(0.0, path.duration, 2e-3)
    samples = [path.sample(t) for t in times]
    gaps = [rectangle_gap(p, half, box.center, box.half_extents) for p, _ in samples]
    assert min(gaps) >= margin - 1e-9
    assert path.minimum_clearance == pytest.approx(min(gaps), abs=5e-4)
    assert max(np.linalg.norm(v) for _, v in samples) <= path.parameters.max_speed + 1e-9
    np.testing.assert_allclose(path.sample(path.duration)[0], [1.6, 0.28], atol=1e-12)
    for t in path.segment_start_times:
        assert np.linalg.norm(path.sample(t)[1]) < 1e-12
    ys = np.array([p[1] for p, _ in samples])
    if obstacle_y < 0.4:
        assert ys.max() > obstacle_y + 0.15 + half[1] + margin - 1e-6
    else:
        assert ys.min() < obstacle_y - 0.15 - half[1] - margin + 1e-6


def test_base_path_reports_blocked_goal():
    path = vamm.BasePath()
    path.add_obstacle(vamm.GroundBox([1.0, 0.0], [0.1, 0.1]))
    assert path.plan([0.0, 0.0], [1.0, 0.0]) == vamm.PlanStatus.GOAL_BLOCKED
    assert not path.planned


def test_sequencer_runs_phases_a_to_e_with_continuous_references():
    door = vamm.Door()
    sequencer = vamm.DoorSequencer(door)
    sequencer.add_obstacle(vamm.GroundBox([0.7, -0.35], [0.15, 0.15]))
    ee_position = np.array([0.738, -0.025, 1.195])
    ee_orientation = np.array([math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0])  # tool z along +x, x down (q0)
    np.testing.assert_allclose(rotation_matrix(ee_orientation), TOOL_Q0, atol=1e-12)
    assert sequencer.plan(ee_position, ee_orientation, [0.0, 0.0, 0.0]) == vamm.PlanStatus.OK
    dt = 2e-3
    letters, previous_twist, worst_jump = [], sequencer.ee_twist, 0.0
    grasp_point = door.grasp_position(0.0, 0.0)
    while not sequencer.finished and sequencer.time < 120.0:
        engaged = np.linalg.norm(sequencer.ee_position - grasp_point) < 0.01
        released = door.lever_past_release(sequencer.lever_reference)
        assert sequencer.update(dt, engaged, released) == vamm.Status.OK
        worst_jump = max(worst_jump, float(np.linalg.norm(sequencer.ee_twist - previous_twist)))
        previous_twist = sequencer.ee_twist
        if not letters or letters[-1] != sequencer.phase.letter:
            letters.append(sequencer.phase.letter)
    assert sequencer.phase == vamm.DoorPhase.DONE
    assert "".join(letters) == "ABCDE-"
    assert worst_jump < 5e-3
    swing = sequencer.parameters.trajectory.swing_angle
    np.testing.assert_allclose(sequencer.ee_position, door.grasp_position(math.pi / 4, swing), atol=1e-9)
    assert sequencer.door_reference == pytest.approx(swing)
    assert sequencer.base_pose[2] == 0.0
    assert sequencer.update(float("nan")) == vamm.Status.INVALID_TIME_STEP


def test_the_lever_axis_point_held_is_the_lever_axis_point_whatever_the_lever_angle():
    door = vamm.Door()
    for lever in (0.0, 0.4, math.pi / 4):
        for angle in (0.0, 0.5):
            position, orientation = door.grasp_pose(lever, angle)
            np.testing.assert_allclose(door.lever_axis_point_held(position, orientation),
                                       door.lever_axis_point(angle), atol=1e-12)


def estimated_door():
    """The door experiment's estimate (hinge radius 3 cm long, handle 2 cm low), the panel 1 deg off."""
    estimate = vamm.DoorParameters()
    estimate.lever_axis_distance += 0.03
    estimate.lever_height -= 0.02
    estimate.yaw += math.radians(1.0)
    return estimate


def test_a_door_re_anchored_on_its_true_hinge_is_the_true_door():
    truth = vamm.Door()
    refit = vamm.Door(vamm.door_about_hinge(estimated_door(), np.asarray(truth.hinge_position)[:2],
                                            truth.lever_axis_point(0.0)))
    for lever, angle in ((0.0, 0.0), (math.pi / 4, 0.7)):
        np.testing.assert_allclose(refit.grasp_position(lever, angle), truth.grasp_position(lever, angle),
                                   atol=1e-12)
    # A lever point 5 cm from the hinge fits no panel: the door of it is refused, the field named.
    bad = vamm.door_about_hinge(vamm.DoorParameters(), [2.2, 0.7], [2.25, 0.7, 1.0])
    with pytest.raises(ValueError, match="lever_axis_distance"):
        vamm.Door(bad)


def test_the_swing_replanner_ends_the_swing_on_the_true_door():
    """A robot holding the true door's handle as the door swings on the planned profile: the replanner
    fits the hinge, re-plans once and the sequencer's reference ends on the true door's arc."""
    truth, planned = vamm.Door(), vamm.Door(estimated_door())
    sequencer = vamm.DoorSequencer(planned)
    replanner = vamm.SwingReplanner(planned)
    assert sequencer.plan([0.738, -0.025, 1.195], [math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0],
                          [0.0, 0.0, 0.0]) == vamm.PlanStatus.OK
    dt, statuses, settled_door = 2e-3, set(), None
    while not sequencer.finished and sequencer.time < 120.0:
        engaged = sequencer.phase in (vamm.DoorPhase.GRASP, vamm.DoorPhase.PRESS, vamm.DoorPhase.PUSH)
        assert sequencer.update(dt, engaged, truth.lever_past_release(sequencer.lever_reference)) == vamm.Status.OK
        if sequencer.phase == vamm.DoorPhase.PRESS:
            statuses.add(sequencer.replan_swing(truth, 1.0))
        if sequencer.phase == vamm.DoorPhase.PUSH and sequencer.lever_settled and settled_door is None:
            settled_door = sequencer.door_reference
        tool = truth.grasp_pose(sequencer.lever_reference, sequencer.door_reference)
        assert replanner.update(sequencer, *tool) == vamm.Status.OK
    assert statuses == {vamm.PlanStatus.WRONG_PHASE}
    assert replanner.replanned and replanner.replan_status == vamm.PlanStatus.OK
    # The fit takes the cycles from the one the press reaches its throw, and is ready 15 deg on.
    assert settled_door > 0.0
    assert math.radians(15.0) <= replanner.replan_door_angle - settled_door < math.radians(16.0)
    np.testing.assert_allclose(replanner.estimator.center, np.asarray(truth.hinge_position)[:2], atol=1e-9)
    swing = sequencer.parameters.trajectory.swing_angle
    np.testing.assert_allclose(sequencer.ee_position, truth.grasp_position(math.pi / 4, swing), atol=1e-9)
    assert sequencer.swing_door.parameters.lever_axis_distance == pytest.approx(0.8)
    with pytest.raises(ValueError, match="blend_duration"):
        config = vamm.SwingReplannerConfig()
        config.blend_duration = 0.0
        vamm.SwingReplanner(planned, config)


def test_sequencer_retries_a_missed_grasp_from_the_pregrasp_pose():
    door = vamm.Door()
    sequencer = vamm.DoorSequencer(door)
    ee_position = np.array([0.738, -0.025, 1.195])
    ee_orientation = np.array([math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0])
    assert sequencer.plan(ee_position, ee_orientation, [0.0, 0.0, 0.0]) == vamm.PlanStatus.OK
    p = sequencer.parameters
    # The pre-grasp pose, computed here: pregrasp_distance back from the grasp point against the push.
    pregrasp = door.grasp_position(0.0, 0.0) - p.trajectory.pregrasp_distance * np.asarray(door.push_direction())
    dt, letters, miss, rest_positions = 1e-3, [], None, []
    while not sequencer.finished and sequencer.time < 120.0:
        # The gripper engages only on its second closing (the first sight of the handle was off).
        engaged = sequencer.grasp_attempt == 2 and sequencer.phase == vamm.DoorPhase.GRASP
        released = door.lever_past_release(sequencer.lever_reference)
        previous = sequencer.phase
        assert sequencer.update(dt, engaged, released) == vamm.Status.OK
        if previous == vamm.DoorPhase.GRASP and sequencer.phase == vamm.DoorPhase.APPROACH:
            miss = sequencer.time
            assert sequencer.retrying and sequencer.grasp_attempt == 2
        if sequencer.retrying and sequencer.reobserve_start + dt < sequencer.time < (
                sequencer.reobserve_start + p.reobserve_duration - dt):
            rest_positions.append(np.asarray(sequencer.ee_position))
        if not letters or letters[-1] != sequencer.phase.letter:
            letters.append(sequencer.phase.letter)
    assert sequencer.phase == vamm.DoorPhase.DONE
    assert "".join(letters) == "BCBCDE-"
    assert sequencer.reobserve_start == pytest.approx(miss + p.trajectory.insert_duration, abs=2 * dt)
    assert len(rest_positions) > 0.9 * p.reobserve_duration / dt
    np.testing.assert_allclose(rest_positions, np.tile(pregrasp, (len(rest_positions), 1)), atol=1e-12)
    # One closing only: the same miss aborts.
    single = vamm.DoorSequencerParameters()
    single.grasp_attempts = 1
    sequencer = vamm.DoorSequencer(door, single)
    assert sequencer.plan(ee_position, ee_orientation, [0.0, 0.0, 0.0]) == vamm.PlanStatus.OK
    while not sequencer.finished and sequencer.time < 120.0:
        sequencer.update(dt)
    assert sequencer.phase == vamm.DoorPhase.ABORTED and sequencer.grasp_attempt == 1
    single.grasp_attempts = 0
    with pytest.raises(ValueError, match="grasp_attempts"):
        vamm.DoorSequencer(door, single)


def test_sequencer_validation_names_the_field():
    parameters = vamm.DoorSequencerParameters()
    parameters.base_follow_fraction = 2.0
    with pytest.raises(ValueError, match="base_follow_fraction"):
        vamm.DoorSequencer(vamm.Door(), parameters)
    bad = vamm.DoorParameters()
    bad.latch_release = 1.2
    with pytest.raises(ValueError, match="latch_release"):
        vamm.Door(bad)


def test_lever_release_profile_against_its_closed_form():
    """The stop phi' = v (1 - t / T)^2 integrated here (phi = phi_r + v T / 3 (1 - (1 - t / T)^3)), then
    the minimum-jerk return to rest_angle, checked at sample times and by central differences."""
    parameters = vamm.LeverReleaseParameters()
    release = vamm.LeverRelease(parameters)
    assert not release.begun
    t0, angle, rate, stop = 10.0, 0.62, 0.4, parameters.stop_duration
    release.begin(t0, angle, rate)
    release.begin(t0 + 0.1, 0.0, 0.0)  # once begun, later calls change nothing
    for t in (0.0, 0.1, 0.2, stop, 0.5):
        left = max(1.0 - t / stop, 0.0)
        phi, phi_rate, _ = release.profile(t0 + t)
        assert phi == pytest.approx(angle + rate * stop / 3.0 * (1.0 - left**3), abs=1e-12)
        assert phi_rate == pytest.approx(rate * left**2, abs=1e-12)
    h = 1e-6
    for t in (0.05, 0.2):
        ahead, behind = release.profile(t0 + t + h)[0], release.profile(t0 + t - h)[0]
        assert (ahead - behind) / (2 * h) == pytest.approx(release.profile(t0 + t)[1], rel=1e-6)
    assert release.held_angle == pytest.approx(angle + rate * stop / 3.0)
    release.update(t0 + 1.0, parameters.clear_door_angle * 0.5)  # the door not yet clear: held
    assert not release.returning
    release.update(t0 + 1.0, parameters.clear_door_angle)
    assert release.returning
    duration, held = parameters.return_duration, release.held_angle
    for u in (0.25, 0.5, 0.75):
        s = u**3 * (10 - 15 * u + 6 * u * u)
        assert release.profile(t0 + 1.0 + u * duration)[0] == pytest.approx(
            held + (parameters.rest_angle - held) * s, abs=1e-12)
    assert release.profile(t0 + 1.0 + duration + 1.0)[:2] == pytest.approx((parameters.rest_angle, 0.0))


def test_lever_release_refuses_non_finite_input_and_changes_nothing():
    release = vamm.LeverRelease()
    assert release.begin(1.0, 0.62, math.nan) == vamm.Status.NON_FINITE_INPUT
    assert not release.begun
    assert release.begin(1.0, 0.62, 0.4) == vamm.Status.OK
    assert release.update(9.0, math.inf) == vamm.Status.NON_FINITE_INPUT
    assert not release.returning
    assert release.update(9.0, 1.0) == vamm.Status.OK and release.returning


def test_sequencer_with_lever_release_lets_the_lever_go_once_the_door_is_clear():
    door = vamm.Door()
    parameters = vamm.DoorSequencerParameters()
    release = parameters.lever_release
    release.enabled = True
    parameters.lever_release = release
    sequencer = vamm.DoorSequencer(door, parameters)
    ee_orientation = np.array([math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0])
    assert sequencer.plan([0.738, -0.025, 1.195], ee_orientation, [0.0, 0.0, 0.0]) == vamm.PlanStatus.OK
    grasp_point = door.grasp_position(0.0, 0.0)
    levers, doors, settled = [], [], []
    while not sequencer.finished and sequencer.time < 120.0:
        engaged = np.linalg.norm(sequencer.ee_position - grasp_point) < 0.01
        released = door.lever_past_release(sequencer.lever_reference)
        assert sequencer.update(1e-3, engaged, released) == vamm.Status.OK
        if sequencer.phase in (vamm.DoorPhase.PUSH, vamm.DoorPhase.DONE):
            levers.append(sequencer.lever_reference)
            doors.append(sequencer.door_reference)
            settled.append(sequencer.lever_settled)
    assert sequencer.phase == vamm.DoorPhase.DONE
    levers, doors, settled = np.array(levers), np.array(doors), np.array(settled)
    # lever_settled: false through the stop, the hold and the return, then true for good, the lever at rest.
    first = int(np.argmax(settled))
    assert 0 < first and not settled[:first].any() and settled[first:].all()
    np.testing.assert_allclose(levers[first:], release.rest_angle, atol=1e-12)
    assert abs(levers[first - 1] - release.rest_angle) > 0.0
    # Pressed no further than a little past the latch's release, held there until the door is clear,
    # then back to rest: the task ends on the door's pose for the lever at rest.
    assert levers.max() < door.parameters.lever_throw - 0.05
    assert levers[doors < release.clear_door_angle].min() >= door.parameters.latch_release - 1e-9
    assert levers[-1] == pytest.approx(release.rest_angle)
    swing = parameters.trajectory.swing_angle
    at_rest = door.grasp_position(release.rest_angle, swing)
    np.testing.assert_allclose(sequencer.ee_position, at_rest, atol=1e-9)
    bad = vamm.DoorSequencerParameters()
    wrong = bad.lever_release
    wrong.return_duration = 0.0
    bad.lever_release = wrong
    with pytest.raises(ValueError, match="lever_release.return_duration"):
        vamm.DoorSequencer(door, bad)
    # A clear angle the swing never reaches would never let the lever turn back.
    beyond = vamm.DoorSequencerParameters()
    far = beyond.lever_release
    far.enabled, far.clear_door_angle = True, beyond.trajectory.swing_angle
    beyond.lever_release = far
    with pytest.raises(ValueError, match="lever_release.clear_door_angle.*swing_angle"):
        vamm.DoorSequencer(door, beyond)

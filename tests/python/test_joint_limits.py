"""Joint position limits as velocity bounds (vamm.JointPositionLimits) and saturation in the null space
(vamm.LimitHandling.SATURATE_IN_NULL_SPACE), against numpy: the bounds' closed form, eq. 6 by numpy's
pseudo-inverse with the held input's column removed, and a reach that drives joint 4 into a stop."""

import numpy as np
import pytest

import vamm

INF = np.inf
JOINT4 = 4 + 3  # joint 4's entry in v = [4 wheel speeds; 7 arm joint speeds]


def gen3_wmm(chain=None):
    return vamm.MobileManipulator(vamm.MecanumBase(r=0.0759, lx=0.319, ly=0.2755), chain or vamm.Chain.gen3(),
                                  mount_xyz=[0.1, 0.0, 0.3], wheel_speed_limit=15.0)


def q0():
    return np.concatenate([[0.2, -0.1, 0.3], vamm.gen3_q0()])


def eq6(J, Jb, xe, xb):
    Jp = np.linalg.pinv(J)
    N = np.eye(J.shape[1]) - Jp @ J
    return Jp @ xe + np.linalg.pinv(Jb @ N) @ (xb - Jb @ Jp @ xe)


def test_bounds_are_the_braking_speed_capped_by_one_cycle():
    limits = vamm.JointPositionLimits(deceleration=2.0, margin=0.1)
    assert limits.enabled and not vamm.JointPositionLimits(0.0).enabled
    q = np.array([0.4, 5.0, -1.95, 0.9 - 1e-7])
    lower_stop = np.array([-1.0, -INF, -2.0, -1.0])
    upper_stop = np.array([1.0, INF, 2.0, 1.0])
    dt = 1e-3
    lower, upper = limits.velocity_bounds(q, lower_stop, upper_stop, dt)

    def speed(d):
        d = np.asarray(d, dtype=float)
        with np.errstate(invalid="ignore"):
            return np.where(d > 0, np.minimum(d / dt, np.sqrt(2 * 2.0 * np.maximum(d, 0))), 0.0)

    np.testing.assert_allclose(upper, speed(upper_stop - 0.1 - q), rtol=1e-14)
    np.testing.assert_allclose(lower, -speed(q - (lower_stop + 0.1)), rtol=1e-14)
    assert lower[2] == 0.0  # inside the margin: only away from the stop
    assert upper[3] == pytest.approx(1e-7 / dt)  # one cycle from the margin: d / dt caps it
    assert limits.approach_speed(0.25, dt) == pytest.approx(1.0)


def test_bad_limits_are_refused_naming_the_field():
    with pytest.raises(ValueError, match="joint_limits.deceleration = -1: must be finite and >= 0"):
        vamm.JointPositionLimits(-1.0)
    with pytest.raises(ValueError, match="joint_limits.margin"):
        vamm.JointPositionLimits(2.0, margin=np.nan)
    with pytest.raises(ValueError, match="leaves no room between a joint's stops"):
        vamm.Controller(gen3_wmm(), joint_limits=vamm.JointPositionLimits(2.0, margin=2.5))


def test_saturation_holds_joint4_and_solves_eq6_with_the_rest():
    wmm = gen3_wmm()
    J, Jb = wmm.ee_jacobian(q0()), wmm.base_task_jacobian(q0(), rows=[0, 1])
    xe = np.array([0.1, 0.0, 0.05, 0.0, 0.0, 0.0])
    xb = np.array([0.02, 0.0])
    limits = np.full(11, 100.0)
    limits[JOINT4] = 0.05
    free = eq6(J, Jb, xe, xb)
    assert abs(free[JOINT4]) > 0.05
    undamped = vamm.AdaptiveDamping(0.0, 0.0)
    common = dict(velocity_limits=limits, ee_damping=undamped, base_damping=undamped)

    scaled = vamm.prioritized_velocity(J, Jb, xe, xb, **common)
    assert scaled.ee.scale < 1.0 and scaled.held_inputs == 0

    held = vamm.prioritized_velocity(J, Jb, xe, xb, limit_handling=vamm.LimitHandling.SATURATE_IN_NULL_SPACE,
                                     **common)
    assert held.status == vamm.Status.OK
    assert held.held_inputs == 1 and held.velocity_limited
    v = held.velocity
    assert v[JOINT4] == np.copysign(0.05, free[JOINT4])
    np.testing.assert_allclose(J @ v, xe, atol=1e-9)
    # The rest: eq. 6 by numpy with joint 4's column taken out and its velocity's effect subtracted.
    mask = np.ones(11)
    mask[JOINT4] = 0.0
    held_velocity = np.zeros(11)
    held_velocity[JOINT4] = v[JOINT4]
    expected = held_velocity + eq6(J * mask, Jb * mask, xe - J @ held_velocity, xb - Jb @ held_velocity)
    np.testing.assert_allclose(v, expected, atol=1e-9 * np.linalg.norm(v))


def test_a_hold_that_only_the_base_level_causes_is_the_per_level_sns_command():
    """Joint 4's bound between the EE level's share and the whole command's: only the base level takes it
    past. Holding it in every level gives, undamped, the per-level saturation of the multi-task SNS: the
    EE level as it was, the hold in the EE's null space, then the base level in the null space of both."""
    wmm = gen3_wmm()
    J, Jb = wmm.ee_jacobian(q0()), wmm.base_task_jacobian(q0(), rows=[0, 1])
    xe = np.array([0.1, 0.0, 0.05, 0.0, 0.0, 0.0])
    xb = np.zeros(2)
    Jp = np.linalg.pinv(J)
    v1 = Jp @ xe
    whole = eq6(J, Jb, xe, xb)
    assert abs(v1[JOINT4]) < abs(whole[JOINT4])
    limits = np.full(11, 100.0)
    limits[JOINT4] = 0.5 * (abs(v1[JOINT4]) + abs(whole[JOINT4]))
    undamped = vamm.AdaptiveDamping(0.0, 0.0)
    held = vamm.prioritized_velocity(J, Jb, xe, xb, velocity_limits=limits, ee_damping=undamped,
                                     base_damping=undamped, limit_handling=vamm.LimitHandling.SATURATE_IN_NULL_SPACE)
    assert held.held_inputs == 1
    bound = np.copysign(limits[JOINT4], whole[JOINT4])
    N1 = np.eye(11) - Jp @ J
    hold = N1[JOINT4:JOINT4 + 1]
    hold_pinv = np.linalg.pinv(hold)
    vh = v1 + hold_pinv @ [bound - v1[JOINT4]]
    Nh = N1 - hold_pinv @ hold
    expected = vh + np.linalg.pinv(Jb @ Nh) @ (xb - Jb @ vh)
    np.testing.assert_allclose(held.velocity, expected, atol=1e-9 * np.linalg.norm(expected))


def test_asymmetric_bounds_let_a_joint_at_its_stop_move_only_away():
    wmm = gen3_wmm()
    J, Jb = wmm.ee_jacobian(q0()), wmm.base_task_jacobian(q0(), rows=[0, 1])
    xe = np.array([0.1, 0.0, 0.05, 0.0, 0.0, 0.0])
    xb = np.zeros(2)
    moving = np.sign(eq6(J, Jb, xe, xb)[JOINT4])
    lower, upper = np.full(11, -20.0), np.full(11, 20.0)
    (upper if moving > 0 else lower)[JOINT4] = 0.0  # the stop lies the way joint 4 would move
    for handling in (vamm.LimitHandling.SCALE, vamm.LimitHandling.SATURATE_IN_NULL_SPACE):
        result = vamm.prioritized_velocity(J, Jb, xe, xb, lower_bounds=lower, upper_bounds=upper,
                                           limit_handling=handling)
        v = result.velocity
        assert np.all(v >= lower) and np.all(v <= upper)
        assert moving * v[JOINT4] <= 0.0
        if handling == vamm.LimitHandling.SCALE:
            assert result.ee.scale == 0.0
        else:
            np.testing.assert_allclose(J @ v, xe, atol=1e-9)
    bad = lower.copy()
    bad[2] = 0.1
    with pytest.raises(ValueError, match=r"lower_bounds\[2\] = 0.1.*: must be <= 0"):
        vamm.prioritized_velocity(J, Jb, xe, xb, lower_bounds=bad)

    stack = vamm.TaskStack(11)
    stack.push(J, xe)
    assert stack.limit_velocity(lower, upper)
    assert np.all(stack.velocity >= lower) and np.all(stack.velocity <= upper)
    np.testing.assert_allclose(J @ stack.velocity, stack.report(0).scale * xe, atol=1e-12)


def gen3_with_joint4_stop(source_dir, lower):
    xml = (source_dir / "sim" / "models" / "gen3" / "gen3.urdf").read_text()
    original = '<limit lower="-2.66" upper="2.66"'
    assert xml.count(original) == 1  # joint 4's
    xml = xml.replace(original, f'<limit lower="{lower!r}" upper="2.66"')
    return vamm.Chain.from_urdf_string(xml, "base_link", "tool_frame")


def test_narrowed_position_limits_are_those_of_a_urdf_with_them(source_dir):
    """Chain.with_position_limits against the URDF parser on the Gen3 description with joint 4's lower
    limit edited: the same limits, and the same kinematics as the chain it came from."""
    stop = 0.6
    urdf_chain = gen3_with_joint4_stop(source_dir, stop)
    chain = vamm.Chain.gen3()
    lower = np.asarray(chain.lower_limits)
    lower[3] = stop
    narrowed = chain.with_position_limits(lower, chain.upper_limits)
    np.testing.assert_array_equal(narrowed.lower_limits, urdf_chain.lower_limits)
    np.testing.assert_array_equal(narrowed.upper_limits, urdf_chain.upper_limits)
    np.testing.assert_array_equal(narrowed.velocity_limits, chain.velocity_limits)
    assert narrowed.joint_names == chain.joint_names
    q = np.linspace(-0.5, 1.2, 7)
    np.testing.assert_array_equal(narrowed.jacobian(q), chain.jacobian(q))
    np.testing.assert_allclose(narrowed.forward(q), urdf_chain.forward(q), atol=1e-12)
    lower[5] = 3.0  # above joint 6's upper limit
    with pytest.raises(ValueError, match="joint index = 5: lower position limit must be <= upper limit"):
        chain.with_position_limits(lower, chain.upper_limits)
    with pytest.raises(ValueError, match="position_limits = 6"):
        chain.with_position_limits(np.zeros(6), chain.upper_limits)


def reach_out(wmm, **options):
    """The EE reference moves 0.2 m outwards at 0.1 m/s while the base reference holds; 3 s at 1 ms."""
    controller = vamm.Controller(wmm, **options)
    q = q0()
    pose = wmm.ee_pose(q)
    start, quat = pose[:3, 3], vamm.quat_from_rotation_matrix(pose[:3, :3])
    controller.reset(start, quat)
    direction = np.array([np.cos(q[2]), np.sin(q[2]), 0.0])
    x_b, dt = q[:2].copy(), 1e-3
    least_joint4, ee_error, base_error, held = INF, 0.0, 0.0, 0
    for k in range(3000):
        t = k * dt
        reference = start + 0.1 * min(t, 2.0) * direction
        twist = np.concatenate([0.1 * direction if t < 2.0 else np.zeros(3), np.zeros(3)])
        status = controller.step(q, np.zeros(6), reference, quat, twist, x_b, np.zeros(2), dt)
        assert status == vamm.Status.OK
        q = q + dt * wmm.coordinate_rates(q, controller.command)
        least_joint4 = min(least_joint4, q[6])
        ee_error = max(ee_error, np.linalg.norm(wmm.ee_pose(q)[:3, 3] - reference))
        base_error = max(base_error, np.linalg.norm(q[:2] - x_b))
        held = max(held, controller.report.held_inputs)
    return least_joint4, ee_error, base_error, held


def test_a_joint_stops_at_its_margin_and_the_ee_slows_or_the_rest_carry_it(source_dir):
    stop, margin = float(vamm.gen3_q0()[3] - 0.3), 0.02
    wmm = gen3_wmm(gen3_with_joint4_stop(source_dir, stop))
    assert wmm.arm.lower_limits[3] == stop
    least, ee_error, _, _ = reach_out(wmm)
    assert least < stop - 0.3 and ee_error < 2e-4  # unbounded, the reach takes joint 4 past the stop
    limits = vamm.JointPositionLimits(deceleration=2.0, margin=margin)

    least, ee_error, base_error, held = reach_out(wmm, joint_limits=limits)
    assert stop + margin - 1e-12 <= least < stop + margin + 1e-3
    assert ee_error > 0.05 and base_error < 1e-3 and held == 0  # SCALE: the EE task gives way

    least, ee_error, base_error, held = reach_out(
        wmm, joint_limits=limits, limit_handling=vamm.LimitHandling.SATURATE_IN_NULL_SPACE)
    assert least >= stop + margin - 1e-12
    assert ee_error < 2e-4 and base_error > 0.05 and held >= 1  # the base, the lower priority, gives way

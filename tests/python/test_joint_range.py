"""The third level's preferred joint ranges (vamm.JointRangeKeeping) against their formula, their
validation, and in the controller against the null space of both tasks."""

import numpy as np
import pytest

import vamm

INF = np.inf


def gen3_wmm():
    return vamm.MobileManipulator(vamm.MecanumBase(r=0.0759, lx=0.319, ly=0.2755), vamm.Chain.gen3(),
                                  mount_xyz=[0.1, 0.0, 0.3], wheel_speed_limit=15.0)


def test_velocity_is_gain_times_the_distance_back_into_the_range():
    lower = np.array([-1.0, -INF, 0.3, -INF, -2.0, -INF, -INF])
    upper = np.array([1.0, INF, INF, INF, 2.0, 0.5, INF])
    keeping = vamm.JointRangeKeeping(lower, upper, gain=4.0)
    assert keeping.enabled
    q = np.array([-1.5, 100.0, 0.1, -100.0, 0.0, 0.9, 0.0])
    np.testing.assert_allclose(keeping.velocity(q), 4.0 * (np.clip(q, lower, upper) - q), atol=1e-15)
    np.testing.assert_allclose(keeping.velocity(q), [2.0, 0, 0.8, 0, 0, -1.6, 0], atol=1e-12)
    assert not vamm.JointRangeKeeping(lower, upper, gain=0.0).enabled
    with pytest.raises(ValueError, match="expected 7"):
        keeping.velocity(np.zeros(6))


def test_bad_ranges_are_refused_naming_the_field():
    free = np.full(7, INF)
    with pytest.raises(ValueError, match="joint_range.gain"):
        vamm.JointRangeKeeping(-free, free, gain=-1.0)
    crossed = free.copy()
    crossed[3] = 0.2
    low = -free
    low[3] = 0.3
    with pytest.raises(ValueError, match="joint_range.lower = 0.3: must not exceed joint_range.upper"):
        vamm.JointRangeKeeping(low, crossed, gain=1.0)
    with pytest.raises(ValueError, match="joint_range.upper"):
        vamm.JointRangeKeeping(-free, free[:6], gain=1.0)
    with pytest.raises(ValueError, match="joint_range.upper"):
        vamm.JointRangeKeeping(-free, np.full(7, np.nan), gain=1.0)
    # The controller wants one entry per arm joint.
    with pytest.raises(ValueError, match="joint_range.lower size = 6: must equal the arm's joint count"):
        vamm.Controller(gen3_wmm(), joint_range=vamm.JointRangeKeeping(-free[:6], free[:6], gain=1.0))


def test_controller_returns_a_joint_to_its_range_within_the_null_space_of_both_tasks():
    # At these coordinates joint 3 (0) has its axis in line with joint 1's (q2 = 0): turning one against
    # the other is self-motion. A preferred range from 0.4 rad up pulls it there.
    wmm = gen3_wmm()
    q = np.concatenate([[0.2, -0.1, 0.3], vamm.gen3_q0()])
    assert q[5] == 0.0 and q[4] == 0.0
    pose = wmm.ee_pose(q)
    quat = vamm.quat_from_rotation_matrix(pose[:3, :3])
    lower = np.full(7, -INF)
    lower[2] = 0.4
    keeping = vamm.JointRangeKeeping(lower, np.full(7, INF), gain=2.0)
    controller = vamm.Controller(wmm, joint_range=keeping)
    plain = vamm.Controller(wmm)
    controller.reset(pose[:3, 3], quat)
    plain.reset(pose[:3, 3], quat)
    dt = 1e-3
    previous = q[5]
    for k in range(3000):
        assert controller.step(q, np.zeros(6), pose[:3, 3], quat, np.zeros(6), q[:2].copy(), np.zeros(2),
                               dt) == vamm.Status.OK
        v = controller.command
        if k == 0:
            # At rest on both references v = N v_0: it moves neither the EE nor the base's x, y.
            assert v[4 + 2] > 0.0
            np.testing.assert_allclose(wmm.ee_jacobian(q) @ v, np.zeros(6), atol=1e-9)
            np.testing.assert_allclose(wmm.base_task_jacobian(q, rows=[0, 1]) @ v, np.zeros(2), atol=1e-9)
        q = q + dt * wmm.coordinate_rates(q, v)
        assert previous - 1e-12 <= q[5] <= 0.4 + 1e-9  # monotone, never past the range's edge
        previous = q[5]
    assert q[5] > 0.3
    np.testing.assert_allclose(wmm.ee_pose(q), pose, atol=1e-6)
    # Inside its range the level adds nothing: the command is eq. 6's, to the last bit.
    assert plain.step(q, np.zeros(6), pose[:3, 3] + [0.002, 0, 0], quat, np.zeros(6), q[:2] + [0.01, 0],
                      np.zeros(2), dt) == vamm.Status.OK
    inside = vamm.Controller(wmm, joint_range=vamm.JointRangeKeeping(q[3:] - 0.1, q[3:] + 0.1, gain=2.0))
    inside.reset(pose[:3, 3], quat)
    assert inside.step(q, np.zeros(6), pose[:3, 3] + [0.002, 0, 0], quat, np.zeros(6), q[:2] + [0.01, 0],
                       np.zeros(2), dt) == vamm.Status.OK
    assert np.linalg.norm(plain.command) > 1e-3
    np.testing.assert_array_equal(inside.command, plain.command)

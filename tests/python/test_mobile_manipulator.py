"""The mobile manipulator from Python: sizes, eq. 1 and eq. 3 Jacobians against finite differences."""

import numpy as np
import pytest

import vamm


def rotation_log(rotation):
    angle = np.arccos(np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0))
    if angle < 1e-12:
        return np.zeros(3)
    skew = (rotation - rotation.T) / (2.0 * np.sin(angle))
    return angle * np.array([skew[2, 1], skew[0, 2], skew[1, 0]])


def ee_rate(wmm, q, q_dot, h=1e-6):
    plus, minus = wmm.ee_pose(q + h * q_dot), wmm.ee_pose(q - h * q_dot)
    return np.concatenate([(plus[:3, 3] - minus[:3, 3]) / (2 * h), rotation_log(plus[:3, :3] @ minus[:3, :3].T) / (2 * h)])


@pytest.mark.parametrize("base, inputs", [(vamm.MecanumBase(0.0759, 0.319, 0.2755), 11),
                                          (vamm.DifferentialDriveBase(0.1, 0.25), 9),
                                          (vamm.OmniBase(), 10)])
def test_ee_jacobian_is_the_twist_of_the_motion_the_inputs_produce(base, inputs):
    wmm = vamm.MobileManipulator(base, vamm.Chain.gen3(), mount_xyz=[0.2, 0.0, 0.3], mount_yaw=0.1)
    assert wmm.coordinates == 10 and wmm.inputs == inputs
    rng = np.random.default_rng(4)
    for _ in range(5):
        q = rng.uniform(-2, 2, 10)
        v = rng.uniform(-1, 1, inputs)
        q_dot = np.concatenate([base.G(q[:3]) @ v[:inputs - 7], v[inputs - 7:]])
        np.testing.assert_allclose(wmm.coordinate_rates(q, v), q_dot, atol=1e-12)
        np.testing.assert_allclose(wmm.ee_jacobian(q) @ v, ee_rate(wmm, q, q_dot), atol=1e-7)
        # J_q against finite differences along each coordinate.
        for k in range(10):
            np.testing.assert_allclose(wmm.generalized_jacobian(q)[:, k], ee_rate(wmm, q, np.eye(10)[k]), atol=1e-7)


def test_base_task_jacobian_selects_rows_of_g_and_has_zero_arm_columns():
    base = vamm.MecanumBase(0.0759, 0.319, 0.2755)
    wmm = vamm.MobileManipulator(base, vamm.Chain.gen3())
    q = np.concatenate([[0.3, -0.2, 0.9], vamm.gen3_q0()])
    position = wmm.base_task_jacobian(q)
    pose = wmm.base_task_jacobian(q, rows=[0, 1, 2])
    assert position.shape == (2, 11) and pose.shape == (3, 11)
    np.testing.assert_array_equal(pose[:, :4], base.G(q[:3]))
    np.testing.assert_array_equal(position, pose[:2])
    assert not pose[:, 4:].any()
    with pytest.raises(ValueError, match="repeated"):
        wmm.base_task_jacobian(q, rows=[0, 0])
    with pytest.raises(ValueError, match="expected 2 or 3"):
        wmm.base_task_jacobian(q, rows=[2])


def test_q0_on_the_world_origin_gives_the_paper_pose_and_limits_are_listed():
    wmm = vamm.MobileManipulator(vamm.MecanumBase(0.0759, 0.319, 0.2755), vamm.Chain.gen3(), wheel_speed_limit=15.0)
    q0 = np.concatenate([np.zeros(3), vamm.gen3_q0()])
    np.testing.assert_allclose(wmm.ee_pose(q0)[:3, 3], [0.538, -0.025, 0.895], atol=1e-3)
    np.testing.assert_array_equal(wmm.input_velocity_limits, [15.0] * 4 + [1.3963] * 4 + [1.2218] * 3)
    with pytest.raises(ValueError, match="10 coordinates"):
        wmm.ee_pose(np.zeros(9))

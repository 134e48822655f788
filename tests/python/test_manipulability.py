"""vamm.log_manipulability against numpy's singular values and finite differences; the controller's arm
conditioning level (vamm.ArmConditioning) against the null space of its two tasks."""

import numpy as np
import pytest

import vamm


def svd_log_manipulability(J, damping):
    sigma = np.linalg.svd(J, compute_uv=False)
    return 0.5 * np.sum(np.log(sigma**2 + damping**2))


def test_value_and_gradient_against_svd_and_finite_differences():
    chain = vamm.Chain.gen3()
    rng = np.random.default_rng(4)
    h = 1e-6
    for damping in (0.0, 0.02):
        for _ in range(5):
            q = rng.uniform(-2.5, 2.5, 7)
            value, gradient = vamm.log_manipulability(chain.jacobian(q), damping)
            assert value == pytest.approx(svd_log_manipulability(chain.jacobian(q), damping), rel=1e-10)
            numeric = [(svd_log_manipulability(chain.jacobian(q + h * e), damping)
                        - svd_log_manipulability(chain.jacobian(q - h * e), damping)) / (2 * h) for e in np.eye(7)]
            np.testing.assert_allclose(gradient, numeric, rtol=1e-5, atol=1e-6)


def test_column_derivative_against_finite_differences():
    chain = vamm.Chain.gen3()
    q = np.random.default_rng(5).uniform(-2.0, 2.0, 7)
    h = 1e-6
    J = chain.jacobian(q)
    for i in range(7):
        step = h * np.eye(7)[i]
        numeric = (chain.jacobian(q + step) - chain.jacobian(q - step)) / (2 * h)
        for c in range(7):
            np.testing.assert_allclose(vamm.jacobian_column_derivative(J, i, c), numeric[:, c], atol=1e-7)


def test_bad_input_raises():
    J = vamm.Chain.gen3().jacobian(np.zeros(7))  # straight up: singular
    with pytest.raises(ValueError, match="numerical failure"):
        vamm.log_manipulability(J, 0.0)
    with pytest.raises(ValueError, match="rows"):
        vamm.log_manipulability(J[:5], 0.1)
    with pytest.raises(IndexError):
        vamm.jacobian_column_derivative(J, 7, 0)
    with pytest.raises(ValueError, match="arm_conditioning.gain"):
        vamm.ArmConditioning(gain=-1.0)
    with pytest.raises(ValueError, match="arm_conditioning.damping"):
        vamm.ArmConditioning(gain=1.0, damping=0.0)


def test_null_space_level_is_the_projection_onto_both_tasks_null_space():
    rng = np.random.default_rng(6)
    J = rng.uniform(-1, 1, (6, 11))
    Jb = np.zeros((2, 11))
    Jb[:, :4] = rng.uniform(-0.2, 0.2, (2, 4))
    xe, xb, v0 = rng.uniform(-0.05, 0.05, 6), rng.uniform(-0.02, 0.02, 2), rng.uniform(-1, 1, 11)
    undamped = vamm.AdaptiveDamping(0.0, 0.0)
    two = vamm.prioritized_velocity(J, Jb, xe, xb, ee_damping=undamped, base_damping=undamped)
    three = vamm.prioritized_velocity(J, Jb, xe, xb, ee_damping=undamped, base_damping=undamped,
                                      secondary_velocity=v0)
    assert three.status == vamm.Status.OK and three.secondary.scale == 1.0
    A = np.vstack([J, Jb])
    N = np.eye(11) - np.linalg.pinv(A) @ A
    np.testing.assert_allclose(three.velocity - two.velocity, N @ v0, atol=1e-9)

    stack = vamm.TaskStack(11)
    assert stack.push(J, xe) == vamm.Status.OK and stack.push(Jb, xb) == vamm.Status.OK
    assert stack.push_null_space(v0) == vamm.Status.OK
    np.testing.assert_allclose(stack.velocity, three.velocity, atol=1e-9)
    np.testing.assert_allclose(stack.null_projector, N, atol=1e-9)  # unchanged by the null-space level


def test_controller_conditioning_moves_only_within_both_tasks_and_raises_the_measure():
    wmm = vamm.MobileManipulator(vamm.MecanumBase(r=0.0759, lx=0.319, ly=0.2755), vamm.Chain.gen3(),
                                 mount_xyz=[0.1, 0.0, 0.3], wheel_speed_limit=15.0)
    q = np.concatenate([[0.2, -0.1, 0.3], [0.3, 0.4, -0.3, 1.2, 0.2, 0.14, 0.1]])
    pose = wmm.ee_pose(q)
    quat = vamm.quat_from_rotation_matrix(pose[:3, :3])
    arm = vamm.Chain.gen3()
    controller = vamm.Controller(wmm, arm_conditioning=vamm.ArmConditioning(gain=1.0))
    controller.reset(pose[:3, 3], quat)
    m_start, gradient = vamm.log_manipulability(arm.jacobian(q[3:]), 0.02)
    dt = 1e-3
    for k in range(1000):
        assert controller.step(q, np.zeros(6), pose[:3, 3], quat, np.zeros(6), q[:2].copy(), np.zeros(2),
                               dt) == vamm.Status.OK
        v = controller.command
        if k == 0:
            # At rest on both references v = N v_0: it moves neither the EE nor the base's x, y.
            assert np.linalg.norm(v) > 1e-3
            np.testing.assert_allclose(wmm.ee_jacobian(q) @ v, np.zeros(6), atol=1e-9)
            np.testing.assert_allclose(wmm.base_task_jacobian(q, rows=[0, 1]) @ v, np.zeros(2), atol=1e-9)
            assert controller.report.arm_log_manipulability == pytest.approx(m_start, rel=1e-12)
            # v_0 = [0; gain dm/dq], so the measure rises at dm/dt = dm/dq . v_m = v_0 . N v_0 / gain >= 0.
            rate = gradient @ v[4:]
            assert rate > 0
        q = q + dt * wmm.coordinate_rates(q, v)
        if k == 0:
            first_step = vamm.log_manipulability(arm.jacobian(q[3:]), 0.02)[0] - m_start
            assert first_step / dt == pytest.approx(rate, rel=1e-2)
    assert vamm.log_manipulability(arm.jacobian(q[3:]), 0.02)[0] > m_start + 1000 * 0.5 * rate * dt
    np.testing.assert_allclose(wmm.ee_pose(q), pose, atol=1e-6)

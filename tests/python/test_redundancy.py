"""vamm.prioritized_velocity and vamm.TaskStack against eq. 6 written out with numpy's SVD pseudo-inverse."""

import numpy as np
import pytest

import vamm

UNDAMPED = vamm.AdaptiveDamping(0.0, 0.0)


def eq6(J, Jb, xe, xb):
    Jp = np.linalg.pinv(J)
    N = np.eye(J.shape[1]) - Jp @ J
    return Jp @ xe + np.linalg.pinv(Jb @ N) @ (xb - Jb @ Jp @ xe)


@pytest.fixture
def tasks():
    rng = np.random.default_rng(11)
    J = rng.uniform(-1, 1, (6, 11))
    Jb = np.zeros((2, 11))
    Jb[:, :4] = rng.uniform(-0.2, 0.2, (2, 4))  # [G_b, 0] of eq. 3
    return J, Jb, rng.uniform(-1, 1, 6), rng.uniform(-0.05, 0.05, 2)


def test_both_tasks_met_and_equal_to_eq6(tasks):
    J, Jb, xe, xb = tasks
    r = vamm.prioritized_velocity(J, Jb, xe, xb)
    assert r.status == vamm.Status.OK
    assert r.ee.damping == 0.0 and r.base.damping == 0.0
    np.testing.assert_allclose(J @ r.velocity, xe, atol=1e-9)
    np.testing.assert_allclose(Jb @ r.velocity, xb, atol=1e-9)
    np.testing.assert_allclose(r.velocity, eq6(J, Jb, xe, xb), atol=1e-9)
    assert np.linalg.norm(r.velocity - np.linalg.pinv(J) @ xe) > 1e-3


def test_infeasible_base_task_keeps_the_ee_task_exact(tasks):
    J, Jb, xe, xb = tasks
    Jb = Jb.copy()
    Jb[0] = 0.05 * J[2]  # base row 0 fixed by the EE task: J_b N loses rank
    r = vamm.prioritized_velocity(J, Jb, xe, np.array([1.0, 0.02]))
    assert r.status == vamm.Status.OK
    np.testing.assert_allclose(J @ r.velocity, xe, atol=1e-9)
    assert r.base.damping == pytest.approx(vamm.default_base_damping().max_damping, rel=1e-6)


def test_ee_damping_bounds_the_output_near_a_singularity():
    rng = np.random.default_rng(3)
    U, _, Vt = np.linalg.svd(rng.uniform(-1, 1, (6, 11)), full_matrices=False)
    xe = rng.uniform(-1, 1, 6)
    damping = vamm.AdaptiveDamping(0.02, 0.05)
    for sigma in [0.0, 1e-5, 0.01, 0.019]:
        s = np.array([2.0, 1.5, 1.0, 0.7, 0.4, sigma])
        J = U @ np.diag(s) @ Vt
        r = vamm.prioritized_velocity(J, np.zeros((2, 11)), xe, np.zeros(2), ee_damping=damping)
        lam2 = r.ee.damping**2
        assert r.ee.damping > 0
        assert np.linalg.norm(r.velocity) <= np.linalg.norm(xe) * np.max(s / (s**2 + lam2)) * (1 + 1e-9)
    s = np.array([2.0, 1.5, 1.0, 0.7, 0.4, 0.03])
    r = vamm.prioritized_velocity(U @ np.diag(s) @ Vt, np.zeros((2, 11)), xe, np.zeros(2), ee_damping=damping)
    assert r.ee.damping == 0.0


def test_velocity_limits_keep_the_ee_direction(tasks):
    J, Jb, xe, xb = tasks
    primary = np.linalg.pinv(J) @ xe
    limits = np.full(11, 10.0)
    limits[6] = 0.5 * abs(primary[6])
    r = vamm.prioritized_velocity(J, Jb, xe, xb, velocity_limits=limits, ee_damping=UNDAMPED,
                                  base_damping=UNDAMPED)
    assert r.velocity_limited
    assert np.all(np.abs(r.velocity) <= limits * (1 + 1e-12))
    np.testing.assert_allclose(J @ r.velocity, r.ee.scale * xe, atol=1e-9)
    assert r.ee.scale == pytest.approx(0.5)
    # The base level keeps the room the EE level leaves: v = s_1 J^+ x_e + s_2 c_2, s_2 in [0, 1].
    unlimited = vamm.prioritized_velocity(J, Jb, xe, xb, ee_damping=UNDAMPED, base_damping=UNDAMPED).velocity
    base = unlimited - primary
    np.testing.assert_allclose(r.velocity, r.ee.scale * primary + r.base.scale * base, atol=1e-9)
    assert 0.0 <= r.base.scale <= 1.0


def test_two_level_stack_is_eq6_and_deeper_levels_respect_those_above(tasks):
    J, Jb, xe, xb = tasks
    stack = vamm.TaskStack(11)
    assert stack.push(J, xe) == vamm.Status.OK
    assert stack.push(Jb, xb) == vamm.Status.OK
    np.testing.assert_allclose(stack.velocity, eq6(J, Jb, xe, xb), atol=1e-9)
    J3 = np.random.default_rng(5).uniform(-1, 1, (3, 11))
    x3 = np.array([0.1, -0.2, 0.3])
    assert stack.push(J3, x3) == vamm.Status.OK
    for Jk, xk in [(J, xe), (Jb, xb), (J3, x3)]:
        np.testing.assert_allclose(Jk @ stack.velocity, xk, atol=1e-8)
    assert stack.levels == 3
    assert stack.report(2).damping == 0.0
    assert np.trace(stack.null_projector) == pytest.approx(0.0, abs=1e-8)  # 6 + 2 + 3 = 11


def test_levels_below_a_damped_level_are_projected_as_eq6_writes_them():
    """P_k = N_{k-1} A_k^+ written out with numpy; the library skips the product only while every level
    above is undamped (where it changes nothing), so a damped top level must still project the rest."""
    rng = np.random.default_rng(8)
    U, _, Vt = np.linalg.svd(rng.uniform(-1, 1, (6, 11)), full_matrices=False)
    J1 = U @ np.diag([2.0, 1.5, 1.0, 0.7, 0.4, 0.004]) @ Vt  # below the threshold: damped
    levels = [(J1, rng.uniform(-1, 1, 6)), (rng.uniform(-1, 1, (2, 11)), rng.uniform(-1, 1, 2)),
              (rng.uniform(-1, 1, (2, 11)), rng.uniform(-1, 1, 2))]
    damping = vamm.AdaptiveDamping(0.02, 0.05)
    stack = vamm.TaskStack(11)
    for Jk, xk in levels:
        assert stack.push(Jk, xk, damping) == vamm.Status.OK
    assert stack.report(0).damping > 0.0
    v, N = np.zeros(11), np.eye(11)
    for k, (Jk, xk) in enumerate(levels):
        A = Jk @ N
        lam2 = stack.report(k).damping ** 2
        P = N @ A.T @ np.linalg.inv(A @ A.T + lam2 * np.eye(len(xk)))
        v, N = v + P @ (xk - Jk @ v), N - P @ A
    np.testing.assert_allclose(stack.velocity, v, atol=1e-9)
    np.testing.assert_allclose(stack.null_projector, N, atol=1e-9)


def test_bad_input_and_bad_configuration(tasks):
    J, Jb, xe, xb = tasks
    bad = xe.copy()
    bad[1] = np.nan
    r = vamm.prioritized_velocity(J, Jb, bad, xb)
    assert r.status == vamm.Status.NON_FINITE_INPUT
    assert not np.any(r.velocity)
    with pytest.raises(ValueError, match="J_b has 10 columns, expected 11"):
        vamm.prioritized_velocity(J, Jb[:, :10], xe, xb)
    with pytest.raises(ValueError, match="threshold = -1: must be finite and >= 0"):
        vamm.AdaptiveDamping(-1.0, 0.1)
    with pytest.raises(ValueError, match="velocity_limits = 0: must be > 0"):
        vamm.prioritized_velocity(J, Jb, xe, xb, velocity_limits=np.zeros(11))

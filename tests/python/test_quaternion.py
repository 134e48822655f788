"""Quaternion functions against scipy's Rotation (a peer implementation) and analytic identities."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import vamm

RNG = np.random.default_rng(7)


def random_quaternions(n):
    q = RNG.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def to_scipy(q_wxyz):
    return Rotation.from_quat(np.roll(q_wxyz, -1))  # scipy is [x, y, z, w]


def test_product_composes_rotations_like_scipy():
    for q1, q2 in zip(random_quaternions(50), random_quaternions(50)):
        expected = (to_scipy(q1) * to_scipy(q2)).as_matrix()
        np.testing.assert_allclose(vamm.quat_to_rotation_matrix(vamm.quat_mul(q1, q2)), expected, atol=1e-12)


def test_inverse_and_associativity():
    a, b, c = random_quaternions(3)
    np.testing.assert_allclose(vamm.quat_mul(a, vamm.quat_inverse(a)), [1, 0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(vamm.quat_mul(vamm.quat_mul(a, b), c), vamm.quat_mul(a, vamm.quat_mul(b, c)),
                               atol=1e-12)


def test_error_shape_zero_for_same_rotation_and_double_cover():
    q = random_quaternions(1)[0]
    e = vamm.quat_error(q, q)
    assert e.shape == (3,)
    assert np.all(e == 0.0)
    assert np.linalg.norm(vamm.quat_error(q, -q)) < 1e-15
    other = random_quaternions(1)[0]
    assert np.allclose(vamm.quat_error(other, q), vamm.quat_error(-other, q))


def test_error_is_half_the_rotation_vector_to_first_order():
    q = random_quaternions(1)[0]
    theta = np.array([3e-5, -1e-5, 2e-5])
    q_d = vamm.quat_mul(vamm.quat_exp(theta), q)
    np.testing.assert_allclose(vamm.quat_error(q_d, q), theta / 2, atol=1e-13)
    # and exactly sin(angle / 2) in magnitude, angle taken the short way (scipy's magnitude is in [0, pi])
    q_d = random_quaternions(1)[0]
    angle = (to_scipy(q_d) * to_scipy(q).inv()).magnitude()
    assert np.linalg.norm(vamm.quat_error(q_d, q)) == pytest.approx(np.sin(angle / 2))


def test_euler_xyz_is_rz_ry_rx_and_gives_the_papers_tool_orientation():
    for a, b, c in RNG.uniform(-np.pi, np.pi, size=(20, 3)):
        expected = Rotation.from_euler("xyz", [a, b, c]).as_matrix()  # extrinsic x, y, z
        np.testing.assert_allclose(vamm.quat_to_rotation_matrix(vamm.quat_from_euler_xyz(a, b, c)), expected,
                                   atol=1e-12)
    r = vamm.quat_to_rotation_matrix(vamm.quat_from_euler_xyz(-np.pi / 2, np.pi / 2, -np.pi / 2))
    np.testing.assert_allclose(r, [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-12)


def test_rotation_matrix_round_trip():
    for q in random_quaternions(20):
        back = vamm.quat_from_rotation_matrix(vamm.quat_to_rotation_matrix(q))
        assert back[0] >= 0
        assert abs(abs(back @ q) - 1) < 1e-12


def test_integration_keeps_unit_norm_and_rate_matches_finite_differences():
    q = random_quaternions(1)[0]
    omega = np.array([0.4, -0.7, 1.3])
    h = 1e-6
    fd = (vamm.quat_integrate(q, omega, h) - vamm.quat_integrate(q, omega, -h)) / (2 * h)
    np.testing.assert_allclose(vamm.quat_rate(q, omega), fd, atol=1e-8)
    for _ in range(5000):
        q = vamm.quat_integrate(q, omega, 0.01)
    assert abs(np.linalg.norm(q) - 1) < 1e-14


def test_rotational_stiffness_is_2_E_transpose_K():
    dq = vamm.quat_exp(np.array([0.3, -0.2, 0.5]))
    k = np.diag([10.0, 4.0, 7.0])
    e = dq[0] * np.eye(3) - np.array([[0, -dq[3], dq[2]], [dq[3], 0, -dq[1]], [-dq[2], dq[1], 0]])
    np.testing.assert_allclose(vamm.quat_E(dq), e, atol=1e-15)
    np.testing.assert_allclose(vamm.quat_rotational_stiffness(dq, k), 2 * e.T @ k, atol=1e-14)


def test_docstrings_present():
    for name in ["quat_mul", "quat_error", "quat_from_euler_xyz", "quat_integrate", "quat_rotational_stiffness"]:
        assert getattr(vamm, name).__doc__

"""Base constraint models from Python: G(q_b) and the wheel-speed maps."""

import numpy as np
import pytest

import vamm


def test_mecanum_g_times_the_wheel_speed_map_is_identity():
    base = vamm.MecanumBase(0.0759, 0.319, 0.2755)
    assert vamm.MecanumBase.inputs == 4
    rng = np.random.default_rng(2)
    for _ in range(10):
        q_b = rng.uniform(-3, 3, 3)
        inverse = np.column_stack([base.inputs_from_rates(q_b, e) for e in np.eye(3)])
        np.testing.assert_allclose(base.G(q_b) @ inverse, np.eye(3), atol=1e-12)


def test_mecanum_g_is_the_rotated_pseudo_inverse_of_the_reference_wheel_matrix():
    r, lx, ly = 0.0475, 0.228, 0.158
    base = vamm.MecanumBase(r, lx, ly)
    # Wheel speeds from the body twist (wz, vx, vy), wheel 1 front-left, 2 front-right, 3 rear-right, 4 rear-left.
    h = np.array([[-(lx + ly), 1, -1], [lx + ly, 1, 1], [lx + ly, 1, -1], [-(lx + ly), 1, 1]]) / r
    f = np.linalg.pinv(h)[[1, 2, 0], :]  # rows reordered to (vx, vy, wz)
    theta = -0.8
    rz = np.array([[np.cos(theta), -np.sin(theta), 0], [np.sin(theta), np.cos(theta), 0], [0, 0, 1]])
    np.testing.assert_allclose(base.G([0.5, 0.1, theta]), rz @ f, atol=1e-12)


def test_differential_drive_cannot_move_sideways():
    base = vamm.DifferentialDriveBase(0.1, 0.25)
    assert vamm.DifferentialDriveBase.inputs == 2
    rng = np.random.default_rng(3)
    for _ in range(10):
        q_b = rng.uniform(-3, 3, 3)
        rates = base.G(q_b) @ rng.uniform(-5, 5, 2)
        lateral = -np.sin(q_b[2]) * rates[0] + np.cos(q_b[2]) * rates[1]
        assert abs(lateral) < 1e-12
    # Least squares: numpy's lstsq on G gives the same wheel speeds.
    q_b, rates = np.array([0.0, 0.0, 0.4]), np.array([0.3, 0.2, -0.5])
    expected = np.linalg.lstsq(base.G(q_b), rates, rcond=None)[0]
    np.testing.assert_allclose(base.inputs_from_rates(q_b, rates), expected, atol=1e-12)


def test_omni_base_inverse_map_undoes_g():
    base = vamm.OmniBase()
    q_b, rates = np.array([1.0, 2.0, 0.7]), np.array([0.1, -0.4, 0.2])
    np.testing.assert_allclose(base.G(q_b) @ base.inputs_from_rates(q_b, rates), rates, atol=1e-12)


def test_invalid_dimensions_raise_value_error():
    with pytest.raises(ValueError, match="wheel_radius"):
        vamm.MecanumBase(0.0, 0.3, 0.2)
    with pytest.raises(ValueError, match="half_track"):
        vamm.DifferentialDriveBase(0.1, -1.0)

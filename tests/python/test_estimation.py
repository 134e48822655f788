"""vamm.WrenchEstimator against independent references: a wrench pushed through J^T by hand, the
exact discrete first-order filter, the damped least-squares bound, and the simulator's applied wrench."""

import math

import numpy as np
import pytest

import vamm
import vamm.sim as vs


def unfiltered():
    config = vamm.WrenchEstimatorConfig()
    config.cutoff_hz = 0.0
    return config


def well_conditioned_jacobian(rng):
    j = rng.normal(size=(6, 7))
    assert np.linalg.svd(j, compute_uv=False).min() > 0.1
    return j


def test_recovers_a_wrench_pushed_through_the_transposed_jacobian():
    rng = np.random.default_rng(3)
    j = well_conditioned_jacobian(rng)
    f = np.array([5.0, -3.0, 4.0, 0.2, 0.1, -0.1])
    tau_model = rng.normal(size=7)
    tau_measured = tau_model - j.T @ f  # J^T f_ext = tau_model - tau_measured
    estimator = vamm.WrenchEstimator(unfiltered())
    assert estimator.update(tau_measured, tau_model, j, 1e-3) == vamm.Status.OK
    np.testing.assert_allclose(estimator.wrench, f, atol=1e-10)
    np.testing.assert_allclose(estimator.raw_wrench, f, atol=1e-10)
    assert estimator.damping == 0.0
    assert estimator.sigma_min == pytest.approx(np.linalg.svd(j, compute_uv=False).min(), rel=1e-6)


def test_a_joint_torque_offset_tared_at_rest_is_removed_at_other_poses():
    rng = np.random.default_rng(11)
    bias = np.array([0.2, -0.15, 0.1, -0.2, 0.02, -0.01, 0.015])  # sensors reading high by this
    tau_model = rng.normal(size=7) * 10.0
    estimator = vamm.WrenchEstimator(unfiltered())
    assert estimator.update(tau_model + bias, tau_model, well_conditioned_jacobian(rng), 0.001) == vamm.Status.OK
    np.testing.assert_allclose(estimator.residual, -bias, atol=1e-12)
    assert estimator.set_torque_offset(estimator.residual) == vamm.Status.OK
    estimator.reset()
    np.testing.assert_allclose(estimator.torque_offset, -bias, atol=1e-12)
    for _ in range(3):
        j = well_conditioned_jacobian(rng)
        f = rng.normal(size=6) * np.array([5, 5, 5, 0.5, 0.5, 0.5])
        tau_true = tau_model - j.T @ f
        assert estimator.update(tau_true + bias, tau_model, j, 0.001) == vamm.Status.OK
        np.testing.assert_allclose(estimator.wrench, f, atol=1e-10)
    bad = bias.copy()
    bad[1] = math.nan
    assert estimator.set_torque_offset(bad) == vamm.Status.NON_FINITE_INPUT
    np.testing.assert_allclose(estimator.torque_offset, -bias, atol=1e-12)


def test_the_filter_is_the_exact_first_order_discretization():
    rng = np.random.default_rng(4)
    j = well_conditioned_jacobian(rng)
    config = vamm.WrenchEstimatorConfig()
    config.cutoff_hz = 20.0
    estimator = vamm.WrenchEstimator(config)
    zero = np.zeros(7)
    assert estimator.update(zero, zero, j, 1e-3) == vamm.Status.OK  # starts the filter at zero
    f = np.array([10.0, 0, 0, 0, 0, 0])
    dt, steps = 1e-3, 50
    for _ in range(steps):
        estimator.update(-j.T @ f, zero, j, dt)
    expected = f * (1.0 - math.exp(-2 * math.pi * 20.0 * dt * steps))
    np.testing.assert_allclose(estimator.wrench, expected, atol=1e-9)
    np.testing.assert_allclose(estimator.raw_wrench, f, atol=1e-9)


def test_a_singular_jacobian_is_damped_within_the_dls_bound():
    rng = np.random.default_rng(5)
    j = well_conditioned_jacobian(rng)
    j[5] = j[4]  # rank 5: the estimate along the lost direction would be unbounded
    estimator = vamm.WrenchEstimator(unfiltered())
    tau_external = rng.normal(size=7)
    assert estimator.update(-tau_external, np.zeros(7), j, 1e-3) == vamm.Status.OK
    lam = estimator.damping
    assert lam == pytest.approx(vamm.WrenchEstimatorConfig().max_damping, rel=1e-3)
    # |(J J^T + l^2 I)^-1 J x| <= |x| / (2 l) for any x: the damped pseudo-inverse's bound.
    assert np.linalg.norm(estimator.wrench) <= np.linalg.norm(tau_external) / (2 * lam) + 1e-9
    assert np.all(np.isfinite(estimator.wrench))


def test_bad_samples_return_a_status_and_keep_the_estimate():
    rng = np.random.default_rng(6)
    j = well_conditioned_jacobian(rng)
    f = np.array([1.0, 2.0, 3.0, 0.0, 0.0, 0.0])
    estimator = vamm.WrenchEstimator(unfiltered())
    estimator.update(-j.T @ f, np.zeros(7), j, 1e-3)
    bad = np.zeros(7)
    bad[2] = np.nan
    assert estimator.update(bad, np.zeros(7), j, 1e-3) == vamm.Status.NON_FINITE_INPUT
    assert estimator.update(np.zeros(7), np.zeros(7), j, 0.0) == vamm.Status.INVALID_TIME_STEP
    np.testing.assert_allclose(estimator.wrench, f, atol=1e-10)


def test_a_bad_configuration_names_the_field():
    config = vamm.WrenchEstimatorConfig()
    config.cutoff_hz = -1.0
    with pytest.raises(ValueError, match="cutoff_hz"):
        vamm.WrenchEstimator(config)


def test_matches_the_simulated_applied_wrench_from_the_harness_torques():
    sim = vs.load("hand_guiding", options="ideal")
    wrench = np.array([4.0, 2.0, -5.0, 0.1, -0.2, 0.15])
    sim.apply_tool_wrench(wrench)
    hold = sim.arm_positions
    for _ in range(1000):
        sim.set_arm_velocities(5.0 * (hold - sim.arm_positions))
        sim.step()
    m = sim.measurement
    estimator = vamm.WrenchEstimator(unfiltered())
    assert estimator.update(m.tau_sensor, m.tau_model, m.jacobian, sim.control_period) == vamm.Status.OK
    np.testing.assert_allclose(estimator.wrench, m.applied_wrench, atol=1e-6)

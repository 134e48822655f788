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


def _dominant_jacobian(rng):
    """A 6 x 7 Jacobian kept well conditioned by an identity block, whatever the draw."""
    j = 0.3 * rng.normal(size=(6, 7))
    j[:, :6] += np.eye(6)
    return j


def _calibration_pose(rng, k, b, load):
    """One rest pose's readings without and with `load`, for sensors reading k tau + b: the true gravity
    torques differ from the model's (its mass errors), and the load sags the arm (`sag`, seen by the
    model too)."""
    j = _dominant_jacobian(rng)
    model, model_error, sag = rng.normal(size=7) * 10.0, rng.normal(size=7) * 0.5, rng.normal(size=7) * 0.2
    true_unloaded = model + model_error
    true_loaded = true_unloaded + sag - j.T @ load
    return dict(unloaded_measured=k * true_unloaded + b, unloaded_model=model,
                loaded_measured=k * true_loaded + b, loaded_model=model + sag, jacobian=j)


SENSITIVITY = np.array([1.0, 1.018, 0.987, 1.012, 0.991, 1.004, 0.983])
OFFSET = np.array([0.15, -0.2, 0.1, 0.18, -0.02, 0.01, 0.015])
WEIGHT = np.array([0.0, 0.0, -2.0 * 9.81, 0.0, 0.2 * 9.81, 0.0])  # 2 kg, 0.1 m off the tool along x


def test_a_known_load_recovers_the_sensors_sensitivities_and_the_model_errors_cancel():
    rng = np.random.default_rng(5)
    calibration = vamm.TorqueSensitivityCalibration()
    for _ in range(4):
        pose = _calibration_pose(rng, SENSITIVITY, OFFSET, WEIGHT)
        assert calibration.add_pose(load=WEIGHT, **pose) == vamm.Status.OK
    assert calibration.poses == 4
    np.testing.assert_allclose(calibration.fit(), SENSITIVITY, atol=1e-12)
    assert all(calibration.identified(j) for j in range(7))

    # Divided out, then tared at rest: the estimate is the applied wrench at any pose; not without it.
    estimators = [vamm.WrenchEstimator(unfiltered()) for _ in range(2)]
    estimators[0].set_torque_sensitivity(calibration.fit())
    tau_model = rng.normal(size=7) * 10.0
    for estimator in estimators:
        estimator.update(SENSITIVITY * tau_model + OFFSET, tau_model, _dominant_jacobian(rng), 1e-3)
        estimator.set_torque_offset(estimator.residual)
    np.testing.assert_allclose(estimators[0].torque_offset, -OFFSET / SENSITIVITY, atol=1e-12)
    f = np.array([10.0, -6.0, 8.0, 0.5, -0.3, 0.2])
    j = _dominant_jacobian(rng)
    for estimator in estimators:
        estimator.update(SENSITIVITY * (tau_model - j.T @ f) + OFFSET, tau_model, j, 1e-3)
    np.testing.assert_allclose(estimators[0].wrench, f, atol=1e-10)
    assert np.abs(estimators[1].wrench - f).max() > 0.02


def test_a_joint_the_load_does_not_turn_keeps_one_and_bad_input_is_refused():
    rng = np.random.default_rng(8)
    calibration = vamm.TorqueSensitivityCalibration()
    vertical = np.array([0.0, 0.0, -19.62, 0.0, 0.0, 0.0])
    for _ in range(3):
        pose = _calibration_pose(rng, SENSITIVITY, OFFSET, vertical)
        pose["jacobian"][:, 0] = [0.3, -0.2, 0.0, 0.0, 0.0, 1.0]  # a vertical axis: no moment from a weight
        pose["loaded_model"][0] = pose["unloaded_model"][0]
        pose["loaded_measured"][0] = pose["unloaded_measured"][0]
        assert calibration.add_pose(load=vertical, **pose) == vamm.Status.OK
    assert not calibration.identified(0) and calibration.identified(1)
    k = calibration.fit()
    assert k[0] == 1.0
    np.testing.assert_allclose(k[1:], SENSITIVITY[1:], atol=1e-12)

    bad = _calibration_pose(rng, SENSITIVITY, OFFSET, vertical)
    bad["loaded_measured"][3] = np.nan
    assert calibration.add_pose(load=vertical, **bad) == vamm.Status.NON_FINITE_INPUT
    assert calibration.poses == 3
    with pytest.raises(ValueError, match="min_load_torque = -1"):
        config = vamm.TorqueSensitivityConfig()
        config.min_load_torque = -1.0
        vamm.TorqueSensitivityCalibration(config)


def test_a_wrong_load_fails_the_fit_naming_the_joint():
    rng = np.random.default_rng(9)
    calibration = vamm.TorqueSensitivityCalibration()
    for _ in range(3):
        pose = _calibration_pose(rng, SENSITIVITY, OFFSET, 1.25 * WEIGHT)
        pose["loaded_model"] = pose["unloaded_model"]  # no sag, so the readings are exactly 1.25 k e
        heavier = pose["jacobian"].T @ (1.25 * WEIGHT)
        pose["loaded_measured"] = pose["unloaded_measured"] - SENSITIVITY * heavier
        calibration.add_pose(load=WEIGHT, **pose)
    with pytest.raises(ValueError, match="sensitivity of joint 1 = 1.25: .*max_sensitivity_error"):
        calibration.fit()


def test_a_sensitivity_that_is_not_finite_and_positive_is_refused_and_changes_nothing():
    estimator = vamm.WrenchEstimator()
    for bad in (0.0, -2.0, np.nan, np.inf):
        k = np.ones(7)
        k[2] = bad
        with pytest.raises(ValueError, match="torque_sensitivity"):
            estimator.set_torque_sensitivity(k)
        np.testing.assert_array_equal(estimator.torque_sensitivity, np.ones(7))


def test_the_harness_calibration_finds_the_drawn_sensitivities_and_lowers_the_estimate_error():
    sim = vs.load("hand_guiding", seed=4)
    start = np.array(sim.q)
    plan = vs.SensitivityCalibrationPlan.gen3()
    result = vs.calibrate_torque_sensitivity(sim, plan)
    assert result.identified == [True] * 7  # joint 1 by the swing
    drawn = np.array(sim.drawn_torque_sensitivity)
    assert np.abs(drawn - 1.0).max() > 0.005  # a draw the calibration has something to find in
    # Each joint's k within four standard errors, bounded as if every pair were two single readings.
    noise = np.array(vs.SimulationOptions().torque_noise.noise_std)  # the default options load() used
    standard_error_bound = np.sqrt(2.0) * noise / np.array(result.load_torque)
    assert np.all(np.abs(np.array(result.sensitivity) - drawn) < 4.0 * standard_error_bound)
    np.testing.assert_array_equal(sim.torque_sensitivity, result.sensitivity)
    np.testing.assert_array_equal(sim.q, start)
    assert sim.tool_load_mass == 0.0
    sim.randomize(5)
    np.testing.assert_array_equal(sim.torque_sensitivity, np.ones(7))
    plan.average_time = 0.0
    with pytest.raises(ValueError, match="average_time = 0"):
        vs.calibrate_torque_sensitivity(sim, plan)
    plan = vs.SensitivityCalibrationPlan.gen3()
    plan.swing_period = 0.0
    with pytest.raises(ValueError, match="swing_period = 0"):
        vs.calibrate_torque_sensitivity(sim, plan)
    plan.swing_cycles = 0  # no swing: joint 1 is not identified and keeps k = 1
    result = vs.calibrate_torque_sensitivity(sim, plan)
    assert result.identified == [False] + [True] * 6 and result.sensitivity[0] == 1.0


def test_a_pair_weighs_by_the_instants_its_readings_average():
    """k = sum(w d e) / sum(w e^2), w = 1 / (1/n_unloaded + 1/n_loaded): against numpy's weighted fit, on
    pairs whose readings disagree (noise), so that the weights matter."""
    rng = np.random.default_rng(11)
    calibration = vamm.TorqueSensitivityCalibration()
    weighted_de, weighted_ee = np.zeros(7), np.zeros(7)
    for n_unloaded, n_loaded in ((1, 1), (300, 300), (1, 50)):
        pose = _calibration_pose(rng, SENSITIVITY, OFFSET, WEIGHT)
        pose["loaded_measured"] = pose["loaded_measured"] + rng.normal(size=7) * 0.05
        assert calibration.add_pose(load=WEIGHT, unloaded_samples=n_unloaded, loaded_samples=n_loaded,
                                    **pose) == vamm.Status.OK
        e = pose["loaded_model"] - pose["unloaded_model"] - pose["jacobian"].T @ WEIGHT
        d = pose["loaded_measured"] - pose["unloaded_measured"]
        w = 1.0 / (1.0 / n_unloaded + 1.0 / n_loaded)
        weighted_de += w * d * e
        weighted_ee += w * e * e
    np.testing.assert_allclose(calibration.fit(), weighted_de / weighted_ee, rtol=1e-12)
    pose = _calibration_pose(rng, SENSITIVITY, OFFSET, WEIGHT)
    for bad in (0.0, -3.0, np.nan):
        assert calibration.add_pose(load=WEIGHT, unloaded_samples=bad, **pose) == vamm.Status.NON_FINITE_INPUT
    assert calibration.poses == 3


def test_the_calibration_mass_weighs_on_the_joints_as_its_wrench_says():
    """Ideal sensing, held at q0: 2 kg hung 0.1 m along the tool's x changes the readings by
    -J^T [m g; (R r) x m g] plus the model's torques over the sag; reset() takes it off."""
    options = vs.SimulationOptions.ideal()
    sim = vs.load("hand_guiding", options=options)
    q0 = np.array(sim.arm_positions)

    def settle():
        for _ in range(1500):
            sim.set_arm_velocities(20.0 * (q0 - np.array(sim.arm_positions)))
            sim.step()
        return sim.measurement

    unloaded = settle()
    offset = np.array([0.1, 0.0, 0.0])
    sim.set_tool_load(2.0, offset)
    assert sim.tool_load_mass == 2.0
    loaded = settle()
    position, quaternion = sim.tool_pose
    rotation = vamm.quat_to_rotation_matrix(np.asarray(quaternion))
    force = np.array([0.0, 0.0, -2.0 * 9.81])
    weight = np.concatenate([force, np.cross(rotation @ offset, force)])
    expected = (np.asarray(loaded.tau_model) - np.asarray(unloaded.tau_model)
                - np.asarray(loaded.jacobian).T @ weight)
    read = np.asarray(loaded.tau_sensor) - np.asarray(unloaded.tau_sensor)
    np.testing.assert_allclose(read, expected, atol=1e-3)
    assert np.abs(expected).max() > 2.0
    np.testing.assert_array_equal(loaded.true_wrench, np.zeros(6))
    np.testing.assert_allclose(loaded.sensor_wrench, weight, atol=1e-3)  # below the wrist sensor
    sim.reset()
    assert sim.tool_load_mass == 0.0
    with pytest.raises(ValueError, match="mass = -1"):
        sim.set_tool_load(-1.0, offset)


def test_a_calibration_pose_against_the_scene_is_refused_and_the_simulation_is_kept():
    """A box under the tool at the plan's first pose: the contact would read as the sensors' error."""
    tool = np.asarray(vs.load("hand_guiding").tool_pose[0])
    scene = vs.SceneSpec.hand_guiding()
    scene.obstacles = [vs.BoxObstacle(x=float(tool[0]), y=float(tool[1]), yaw=0.0, length=0.2, width=0.2,
                                      height=float(tool[2]) + 0.02)]
    sim = vs.load(scene, seed=1)
    start = np.array(sim.q)
    with pytest.raises(ValueError, match=r"poses\[0\] puts the tool in contact with the scene"):
        vs.calibrate_torque_sensitivity(sim)
    np.testing.assert_array_equal(sim.q, start)
    assert sim.time == 0.0
    np.testing.assert_array_equal(sim.torque_sensitivity, np.ones(7))

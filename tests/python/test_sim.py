"""vamm.sim from Python: scenes, step-by-step scripting, measurements and errors, checked against
independent references (the paper's x_e0, the kinematic integral of G, the applied wrench, the
spring-damper law of the operator)."""

import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import vamm
import vamm.sim as vs


def test_scenes_load_and_start_at_the_paper_q0():
    door = vs.load("door")
    hand = vs.load("hand_guiding")
    assert door.has_door and not hand.has_door
    np.testing.assert_allclose(door.q, vs.Simulation.paper_q0())
    np.testing.assert_allclose(door.q[6], 53 * math.pi / 180)
    position, quaternion = door.tool_pose
    # REFERENCE x_e0 = (0.538, -0.0246, 0.895) in the arm-base frame, mounted at (0.20, 0, 0.30).
    np.testing.assert_allclose(position, [0.738, -0.0246, 1.195], atol=1e-3)
    # Tool z along +x: R = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]] is a +90 degree turn about y.
    np.testing.assert_allclose(np.abs(quaternion), [math.sqrt(0.5), 0, math.sqrt(0.5), 0], atol=1e-12)
    assert door.latched and not door.grasped
    assert door.base_obstacle_clearance == pytest.approx(0.95 - 0.15 - 0.36)


def test_scene_spec_places_obstacles_and_the_door():
    spec = vs.SceneSpec()
    spec.door = True
    spec.door_placement = vs.DoorPlacement(x=3.0, y=0.5)
    spec.obstacles = [vs.BoxObstacle(x=-1.0, y=0.0, length=0.2, width=0.2)]
    sim = vs.load(spec)
    # Chassis rear face at -0.36 m, box face at -1.0 + 0.1.
    assert sim.base_obstacle_clearance == pytest.approx(0.9 - 0.36)
    assert "obstacle_0" in vs.compose_scene_xml(spec)


def test_the_base_follows_wheel_speeds_as_the_integral_of_g():
    sim = vs.load("hand_guiding")
    base = sim.mecanum_base()
    assert isinstance(base, vamm.MecanumBase)
    wheels = base.inputs_from_rates(np.zeros(3), np.array([0.2, -0.1, 0.0]))
    command = np.concatenate([wheels, np.zeros(7)])
    for _ in range(2000):
        sim.command(command)
        sim.step()
    # Straight crab at (0.2, -0.1) m/s for 2 s, less the servo lag of about 15 ms.
    expected = np.array([0.2, -0.1]) * 2.0
    np.testing.assert_allclose(sim.base_pose[:2], expected, atol=0.01)
    np.testing.assert_allclose(sim.base_rates[:2], [0.2, -0.1], atol=1e-3)


def test_an_applied_wrench_is_read_back_by_estimator_and_sensor():
    sim = vs.load("hand_guiding", options="ideal")
    wrench = np.array([5.0, -3.0, 4.0, 0.2, 0.1, -0.1])
    sim.apply_tool_wrench(wrench)
    hold = sim.arm_positions
    for _ in range(1500):
        sim.set_arm_velocities(5.0 * (hold - sim.arm_positions))
        sim.step()
    m = sim.measurement
    np.testing.assert_allclose(m.applied_wrench, wrench)
    np.testing.assert_allclose(m.estimated_wrench, wrench, atol=1e-6)
    np.testing.assert_allclose(m.sensor_wrench, wrench, atol=1e-3)
    np.testing.assert_allclose(m.true_wrench, wrench)
    assert m.estimator_status == vamm.Status.OK
    assert m.time == pytest.approx(sim.time - sim.control_period)


def test_the_operator_hand_is_the_stated_spring_damper_on_a_minimum_jerk_anchor():
    sim = vs.load("hand_guiding", options="ideal")
    hand = vs.OperatorParameters()
    hand.start_time = 0.1
    hand.duration = 0.5
    hand.release_time = 0.8
    start, _ = sim.tool_pose
    sim.attach_operator(hand)
    for k in range(1000):
        position, _ = sim.tool_pose
        velocity = sim.tool_twist[:3]
        t = sim.time
        sim.step()
        tau = min(max((t - hand.start_time) / hand.duration, 0.0), 1.0)
        s = tau**3 * (10 - 15 * tau + 6 * tau**2)
        s_rate = 30 * tau**2 * (1 - tau) ** 2 / hand.duration if 0 < tau < 1 else 0.0
        anchor = start + s * np.asarray(hand.displacement)
        expected = np.zeros(6)
        if t < hand.release_time:
            expected[:3] = hand.stiffness * (anchor - position) + hand.damping * (
                s_rate * np.asarray(hand.displacement) - velocity
            )
        np.testing.assert_allclose(sim.measurement.applied_wrench, expected, atol=1e-9)
    # The hand let go at 0.8 s; the tool had moved along the push.
    assert sim.tool_pose[0][0] - start[0] > 0.002


def test_operator_variation_is_reproducible_and_bounded():
    nominal = vs.OperatorParameters()
    variation = vs.OperatorVariation()
    a = vs.sample_operator(nominal, variation, 7)
    b = vs.sample_operator(nominal, variation, 7)
    c = vs.sample_operator(nominal, variation, 8)
    assert a.stiffness == b.stiffness and a.start_time == b.start_time
    assert a.stiffness != c.stiffness
    for trial in (a, c):
        assert abs(trial.stiffness / nominal.stiffness - 1) <= variation.stiffness
        assert abs(trial.duration / nominal.duration - 1) <= variation.duration
        assert trial.release_time - trial.start_time == pytest.approx(nominal.release_time - nominal.start_time)


def test_the_grasp_refuses_out_of_tolerance():
    sim = vs.load("door")
    assert sim.grasp_distance > 1.0
    assert not sim.try_grasp()
    assert not sim.grasped


def test_the_grasp_rotation_is_the_grasp_angle_as_a_vector_in_the_grasp_frame():
    sim = vs.load("door")
    rng = np.random.default_rng(5)
    for _ in range(4):
        q = vs.Simulation.paper_q0()
        q[3:] += rng.uniform(-0.5, 0.5, 7)
        sim.reset(q)
        turn = np.asarray(sim.grasp_rotation)
        assert turn.shape == (3,)
        assert np.linalg.norm(turn) == pytest.approx(sim.grasp_angle, abs=1e-12)
    tolerance = ET.parse(pathlib.Path(vs.models_dir()) / "door.xml").find(
        ".//numeric[@name='vamm_grasp_tolerance']").get("data").split()
    assert len(tolerance) == 4  # a distance, then one bound per grasp-frame axis


def test_a_joint_space_tare_at_rest_zeroes_the_estimate_and_a_new_draw_clears_it():
    options = vs.SimulationOptions()
    noise = options.torque_noise
    noise.noise_std = np.zeros(7)  # the offsets alone, so that zero is exact
    noise.scale_error_max = 0.0
    options.torque_noise = noise
    sim = vs.load("hand_guiding", options, seed=4)
    sim.reset(vs.Simulation.paper_q0())
    residuals = []
    for _ in range(200):
        sim.step()
        m = sim.measurement
        residuals.append(np.asarray(m.tau_model) - np.asarray(m.tau_sensor))
    untared = np.asarray(sim.measurement.estimated_wrench)
    assert np.abs(untared).max() > 0.05  # the drawn offsets read as a wrench
    offset = np.mean(residuals[100:], axis=0)
    assert sim.set_torque_offset(offset) == vamm.Status.OK
    np.testing.assert_allclose(sim.torque_offset, offset)
    for _ in range(5):
        sim.step()
    # At rest only the model's (mass and centre-of-mass) errors remain, and they do not change.
    assert np.abs(np.asarray(sim.measurement.estimated_wrench)).max() < 1e-3 * np.abs(untared).max() + 1e-6
    assert sim.set_torque_offset(np.full(7, math.nan)) == vamm.Status.NON_FINITE_INPUT
    np.testing.assert_allclose(sim.torque_offset, offset)
    sim.randomize(5)
    assert not np.any(sim.torque_offset)


def test_a_bad_sensitivity_error_names_the_field():
    options = vs.SimulationOptions()
    noise = options.torque_noise
    noise.scale_error_max = 1.5
    options.torque_noise = noise
    with pytest.raises(vs.SimulationError, match="scale_error_max = 1.5"):
        vs.load("door", options)


def test_door_dynamics_default_to_door_xml_and_bad_values_name_the_field():
    # door.xml as MuJoCo reads it: a joint spring is stiffness k about springref, so the torque at the
    # joint's zero (the preload) is -k springref.
    joints = {j.get("name"): j for j in ET.parse(pathlib.Path(vs.models_dir()) / "door.xml").iter("joint")}
    hinge, lever = joints["door_hinge"], joints["lever_hinge"]
    dynamics = vs.DoorDynamics()
    assert dynamics.closer_rate == float(hinge.get("stiffness"))
    preload = {j.get("name"): -float(j.get("stiffness")) * float(j.get("springref")) for j in (hinge, lever)}
    assert dynamics.closer_preload == pytest.approx(preload["door_hinge"])
    assert (dynamics.hinge_damping, dynamics.hinge_friction) == (float(hinge.get("damping")),
                                                                 float(hinge.get("frictionloss")))
    assert dynamics.lever_rate == float(lever.get("stiffness"))
    assert dynamics.lever_preload == pytest.approx(preload["lever_hinge"])
    assert dynamics.lever_damping == float(lever.get("damping"))
    free = vs.DoorDynamics.without_closer()
    assert (free.closer_preload, free.closer_rate, free.hinge_damping) == (0.0, 0.0, dynamics.hinge_damping)
    spec = vs.SceneSpec.door_opening()
    spec.door_dynamics = free
    assert vs.load(spec).has_door
    spec.door_dynamics.closer_preload = 2.0  # a preload without a rate: no joint spring can hold it
    with pytest.raises(vs.SimulationError, match="door_dynamics.closer_preload"):
        vs.load(spec)
    spec.door_dynamics = vs.DoorDynamics()
    spec.door_dynamics.hinge_damping = -1.0
    with pytest.raises(vs.SimulationError, match="door_dynamics.hinge_damping"):
        vs.load(spec)


def test_the_grip_closing_time_comes_from_the_scene_and_is_validated():
    grasp_xml = ET.parse(pathlib.Path(vs.models_dir()) / "grasp.xml")
    stated = float(grasp_xml.find(".//numeric[@name='vamm_grip_closing_time']").get("data"))
    sim = vs.load("door")
    assert sim.grip_closing_time == stated
    assert sim.grip_strength == 0.0  # not grasped
    sim.grip_closing_time = 0.0
    assert sim.grip_closing_time == 0.0
    with pytest.raises(vs.SimulationError, match="-0.5"):
        sim.grip_closing_time = -0.5
    with pytest.raises(ValueError, match="finite"):
        sim.grip_closing_time = float("inf")
    assert sim.grip_closing_time == 0.0  # the bad values changed nothing


def test_errors_are_python_exceptions():
    with pytest.raises(vs.SimulationError, match="no_such.xml"):
        vs.Simulation("no_such.xml", vs.SimulationOptions())
    with pytest.raises(ValueError, match="unknown scene"):
        vs.load("no such scene")
    with pytest.raises(ValueError, match="no field"):
        vs.load("door", colour="red")
    sim = vs.load("hand_guiding")
    sim.apply_tool_wrench(np.array([0, 0, 1e30, 0, 0, 0]))
    with pytest.raises(vs.DivergenceError, match="diverged"):
        sim.step()
    assert issubclass(vs.DivergenceError, RuntimeError)
    sim.reset()
    sim.step()


def hand_guiding_log(law):
    sim = vs.load("hand_guiding")
    sim.attach_operator(vs.OperatorParameters())
    return vs.run_trial(sim, law, **vs.hold_reference(sim, 7.0))


def test_run_trial_returns_the_closed_loop_log_as_numpy_arrays():
    log = hand_guiding_log("variable")
    assert log["status"] == vamm.Status.OK and not log["diverged"], log["message"]
    n = 7000
    assert log["time"].shape == (n,)
    assert log["q"].shape == (n, 10)
    assert log["command"].shape == (n, 11)
    assert log["tool_pose"].shape == (n, 7) and log["true_wrench"].shape == (n, 6)
    np.testing.assert_allclose(np.diff(log["time"]), 0.001)
    # The operator pushes along +x and the tool yields along it, then returns.
    assert log["true_wrench"][3500, 0] > 2.0
    assert log["tool_pose"][:, 0].max() - log["tool_pose"][0, 0] > 0.01
    assert abs(log["tool_pose"][-1, 0] - log["reference_pose"][-1, 0]) < 0.003
    assert np.isnan(log["tank_energy"]).all()
    assert 0.0 <= log["alpha"][:, 0].min() and log["alpha"][:, 0].max() <= 1.0


def test_the_variable_law_needs_less_operator_force_than_the_fixed_one():
    peak = {law: np.linalg.norm(hand_guiding_log(law)["true_wrench"][:, :3], axis=1).max() for law in ("fixed", "variable")}
    assert peak["variable"] < 0.6 * peak["fixed"]


def test_run_trial_rejects_bad_references():
    sim = vs.load("hand_guiding")
    reference = vs.hold_reference(sim, 0.1)
    with pytest.raises(ValueError, match="gain law"):
        vs.run_trial(sim, "stiff", **reference)
    reference["base"] = np.zeros((5, 2))
    with pytest.raises(ValueError, match="rows"):
        vs.run_trial(sim, "variable", **reference)


def test_non_finite_commands_return_the_status_and_hold_the_robot_still():
    sim = vs.load("hand_guiding", options="ideal")
    assert sim.set_base_rates(np.array([0.2, 0.0, 0.0])) == vamm.Status.OK
    assert sim.set_arm_velocities(np.full(7, 0.2)) == vamm.Status.OK
    for _ in range(300):
        sim.step()
    assert sim.base_rates[0] == pytest.approx(0.2, abs=0.005)
    assert sim.set_base_rates(np.array([np.nan, 0.0, 0.0])) == vamm.Status.NON_FINITE_INPUT
    assert sim.set_arm_velocities(np.full(7, np.inf)) == vamm.Status.NON_FINITE_INPUT
    for _ in range(500):
        sim.step()
    assert np.linalg.norm(sim.base_rates) < 0.005
    assert np.abs(sim.arm_velocities).max() < 0.01
    command = np.full(11, 0.2)
    command[7] = np.nan
    assert sim.command(command) == vamm.Status.NON_FINITE_INPUT
    # The next good command acts as if the bad ones never came.
    assert sim.set_base_rates(np.array([0.0, 0.1, 0.0])) == vamm.Status.OK
    for _ in range(500):
        sim.step()
    assert sim.base_rates[1] == pytest.approx(0.1, abs=0.005)


def test_a_non_finite_external_wrench_is_refused_and_the_previous_one_stays():
    sim = vs.load("hand_guiding", options="ideal")
    push = np.array([5.0, 0, 0, 0, 0, 0])
    assert sim.apply_tool_wrench(push) == vamm.Status.OK
    assert sim.apply_tool_wrench(np.array([np.nan, 0, 0, 0, 0, 0])) == vamm.Status.NON_FINITE_INPUT
    sim.step()
    np.testing.assert_allclose(sim.measurement.applied_wrench, push)


def test_scene_errors_are_value_errors_naming_the_file_and_field():
    assert issubclass(vs.SimulationError, ValueError)
    with pytest.raises(ValueError, match=r"vamm_scene\.xml.*control_period"):
        vs.load("hand_guiding", control_period=0.00123)

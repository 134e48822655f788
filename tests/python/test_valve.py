"""Valve model, valve trajectory and the harness's valve through the Python bindings, each checked against
an independent reference: rotations about the stem computed here with numpy (Rodrigues' formula),
finite differences, valve.xml as parsed here, and the friction law of the stem."""

import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import vamm
from rotations import rotation_matrix
import vamm.sim as vs


def about(axis, angle):
    """Rodrigues' rotation matrix about a unit axis."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def tilted():
    p = vamm.ValveParameters()
    p.hub_position = np.array([0.9, -0.2, 0.95])
    p.yaw, p.rim_radius, p.grasp_angle = 2.6, 0.15, -0.5
    return p


def test_the_grasp_frame_turns_about_the_stem_as_rodrigues_says():
    p = tilted()
    valve = vamm.Valve(p)
    s = np.array([math.cos(p.yaw), math.sin(p.yaw), 0.0])
    np.testing.assert_allclose(valve.stem_axis, s, atol=1e-15)
    top = np.array([0.0, 0.0, p.rim_radius])
    start = np.asarray(p.hub_position) + about(s, p.grasp_angle) @ top
    inward = -(start - p.hub_position) / p.rim_radius  # the gripper's x: toward the hub
    gripper0 = np.column_stack([inward, np.cross(-s, inward), -s])
    for angle in (-2.0, 0.0, 0.6, 3.0):
        turned = p.hub_position + about(s, angle) @ (start - p.hub_position)
        np.testing.assert_allclose(valve.grasp_position(angle), turned, atol=1e-12)
        np.testing.assert_allclose(rotation_matrix(valve.grasp_orientation(angle)), about(s, angle) @ gripper0,
                                   atol=1e-12)
        assert valve.valve_angle_held(valve.grasp_orientation(angle)) == pytest.approx(angle, abs=1e-12)
        h, rate = 1e-6, -0.8
        twist = valve.grasp_twist(angle, rate)
        velocity = (valve.grasp_position(angle + rate * h) - valve.grasp_position(angle - rate * h)) / (2 * h)
        np.testing.assert_allclose(twist[:3], velocity, atol=1e-8)
        np.testing.assert_allclose(twist[3:], rate * s, atol=1e-15)


def test_the_trajectory_inserts_along_the_stem_and_turns_by_the_angle():
    parameters = vamm.ValveTrajectoryParameters()
    parameters.turn_angle, parameters.turn_duration = -1.2, 4.0
    trajectory = vamm.ValveTrajectory(vamm.Valve(tilted()), parameters)
    valve = trajectory.valve
    grasp, _, _ = trajectory.grasp_pose()
    pregrasp, _, _ = trajectory.pregrasp_pose()
    np.testing.assert_allclose(pregrasp - grasp, 0.1 * valve.stem_axis, atol=1e-15)
    position, _, twist = trajectory.insertion(0.0)
    np.testing.assert_allclose(position, pregrasp, atol=1e-15)
    position, _, twist = trajectory.insertion(parameters.insert_duration)
    np.testing.assert_allclose(position, grasp, atol=1e-15)
    assert np.all(twist == 0.0)
    for t in (0.5, 2.0, 3.7):
        position, quaternion, twist = trajectory.turn(t)
        angle, rate = trajectory.turn_profile(t)
        np.testing.assert_allclose(position, valve.grasp_position(angle), atol=1e-15)
        np.testing.assert_allclose(twist, valve.grasp_twist(angle, rate), atol=1e-15)
        ahead, behind = trajectory.turn(t + 1e-6)[0], trajectory.turn(t - 1e-6)[0]
        np.testing.assert_allclose(twist[:3], (ahead - behind) / 2e-6, atol=1e-7)
    position, quaternion, _ = trajectory.turn(parameters.turn_duration)
    assert valve.valve_angle_held(quaternion) == pytest.approx(-1.2)
    assert trajectory.total_duration == pytest.approx(parameters.insert_duration + 4.0)


def test_bad_valve_parameters_name_the_field():
    p = vamm.ValveParameters()
    p.rim_radius = -0.1
    with pytest.raises(ValueError, match="rim_radius"):
        vamm.Valve(p)
    parameters = vamm.ValveTrajectoryParameters()
    parameters.turn_angle = 4.0
    with pytest.raises(ValueError, match="turn_angle = 4"):
        vamm.ValveTrajectory(vamm.Valve(), parameters)
    with pytest.raises(ValueError, match="non-finite input"):
        vamm.ValveTrajectory(vamm.Valve()).turn(math.nan)


def test_the_valve_scene_is_the_library_default_valve_and_valve_xml():
    sim = vs.load("valve")
    assert sim.has_valve and sim.has_grasp and not sim.has_door
    assert sim.valve_angle == 0.0 and not sim.grasped
    # The harness's grasp site is where the library's default valve has its grasp point.
    to_grasp = np.linalg.norm(sim.tool_pose[0] - vamm.Valve().grasp_position(0.0))
    np.testing.assert_allclose(sim.grasp_distance, to_grasp, atol=1e-12)
    stem = next(j for j in ET.parse(pathlib.Path(vs.models_dir()) / "valve.xml").iter("joint")
                if j.get("name") == "valve_stem")
    dynamics = vs.ValveDynamics()
    assert (dynamics.friction, dynamics.damping) == (float(stem.get("frictionloss")), float(stem.get("damping")))
    frame = next(b for b in ET.parse(pathlib.Path(vs.models_dir()) / "valve.xml").iter("body")
                 if b.get("name") == "valve_frame")
    placement = vs.ValvePlacement()
    assert [placement.x, placement.y, 0.0] == [float(v) for v in frame.get("pos").split()]
    assert placement.yaw == pytest.approx(float(frame.get("euler").split()[2]), abs=1e-12)


def test_bad_valve_scenes_are_refused_naming_the_value():
    spec = vs.SceneSpec.valve_turning()
    spec.valve_dynamics = vs.ValveDynamics(friction=-1.0)
    with pytest.raises(vs.SimulationError, match="valve_dynamics.friction = -1"):
        vs.load(spec)
    spec = vs.SceneSpec.valve_turning()
    spec.door = True
    with pytest.raises(vs.SimulationError, match="door and valve"):
        vs.load(spec)


def test_a_moved_valve_stands_where_its_placement_puts_it():
    spec = vs.SceneSpec.valve_turning()
    spec.valve_placement = vs.ValvePlacement(x=1.1, y=-0.2, yaw=3.0)
    sim = vs.load(spec)
    p = vamm.ValveParameters()
    p.hub_position, p.yaw = np.array([1.1, -0.2, 1.05]), 3.0
    to_grasp = np.linalg.norm(sim.tool_pose[0] - vamm.Valve(p).grasp_position(0.0))
    np.testing.assert_allclose(sim.grasp_distance, to_grasp, atol=1e-12)


def test_the_grips_holding_force_is_the_grasp_files_and_bad_values_are_refused():
    for scene, model in (("valve", "valve_grasp.xml"), ("door", "grasp.xml")):
        root = ET.parse(pathlib.Path(vs.models_dir()) / model).getroot()
        stated = float(root.find("custom/numeric[@name='vamm_grip_holding_force']").get("data"))
        sim = vs.load(scene)
        assert sim.grip_holding_force == stated
        assert not sim.grasp_slipped
    sim.grip_holding_force = math.inf  # a grip that never slips
    assert sim.grip_holding_force == math.inf
    for bad in (0.0, -5.0, math.nan):
        with pytest.raises(vs.SimulationError, match="grip holding force"):
            sim.grip_holding_force = bad
    assert sim.grip_holding_force == math.inf

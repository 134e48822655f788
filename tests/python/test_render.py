"""Offscreen rendering through the bindings (vamm.render) and the replayed videos of the experiments
(vamm.experiments.video): a frame of the default scene is not blank, the robot is drawn where MuJoCo's
kinematics and the camera's pinhole geometry put it and moves with it, rendering leaves the simulation
alone, and a written GIF has one frame per sampled log row."""

import numpy as np
import pytest
from PIL import Image

import vamm.render as render
import vamm.sim as vamm_sim
from vamm.experiments import video


def door_at_q0():
    sim = vamm_sim.load("door")
    sim.reset(vamm_sim.Simulation.paper_q0())
    return sim


def project(camera, point, width, height, fovy_deg=45.0):
    """Pixel (column, row) of a world point for MuJoCo's free camera (default <visual><global fovy>):
    the camera sits `distance` behind lookat along the forward direction of azimuth and elevation."""
    az, el = np.radians(camera.azimuth), np.radians(camera.elevation)
    forward = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    right = np.array([np.sin(az), -np.cos(az), 0.0])
    up = np.cross(right, forward)
    relative = np.asarray(point) - (np.asarray(camera.lookat) - camera.distance * forward)
    focal = 0.5 * height / np.tan(np.radians(fovy_deg) / 2.0)
    depth = relative @ forward
    return 0.5 * width + focal * (relative @ right) / depth, 0.5 * height - focal * (relative @ up) / depth


def test_frame_of_default_scene_is_not_blank():
    sim = door_at_q0()
    renderer = render.Renderer(sim, width=320, height=240)
    renderer.set_state(sim)
    image = renderer.render()
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8
    colours = np.unique(image.reshape(-1, 3), axis=0)
    assert len(colours) > 200
    assert image.std() > 20.0


def test_tool_is_drawn_where_its_kinematics_put_it_and_moves_with_the_robot():
    sim = door_at_q0()
    camera = render.Camera(lookat=[0.5, 0.0, 0.6], distance=2.0, azimuth=90.0, elevation=-20.0)
    renderer = render.Renderer(sim, width=320, height=240)
    renderer.set_state(sim)
    before = renderer.render(camera)
    tool_before, _ = sim.tool_pose  # MuJoCo's own forward kinematics of the same state

    renderer.set_joint("base_x", 0.4)
    renderer.set_joint("joint_1", 0.6)
    after = renderer.render(camera)
    changed = np.any(before != after, axis=2)
    assert changed.sum() > 1000
    # The old tool position is among the changed pixels: the gripper (dark) left it.
    column, row = project(camera, tool_before, 320, 240)
    window = changed[int(row) - 3:int(row) + 4, int(column) - 3:int(column) + 4]
    assert window.any()


def test_rendering_leaves_the_simulation_untouched():
    rates, velocities = np.array([0.1, 0.05, 0.02]), np.array([0.2, -0.1, 0.3, 0.1, -0.2, 0.1, 0.3])
    drawn, plain = door_at_q0(), door_at_q0()
    renderer = render.Renderer(drawn, width=96, height=72)
    for sim in (drawn, plain):
        sim.set_base_rates(rates)
        sim.set_arm_velocities(velocities)
    for _ in range(30):
        renderer.set_state(drawn)
        renderer.render()
        drawn.step()
        plain.step()
    np.testing.assert_array_equal(drawn.q, plain.q)
    np.testing.assert_array_equal(drawn.qd, plain.qd)


def test_bad_requests_are_refused_naming_the_value():
    sim = door_at_q0()
    with pytest.raises(ValueError, match="641x100"):
        render.Renderer(sim, width=641, height=100)
    renderer = render.Renderer(sim, width=64, height=48)
    with pytest.raises(ValueError, match="no_such_joint"):
        renderer.set_joint("no_such_joint", 0.0)
    with pytest.raises(ValueError, match="no_such_camera"):
        renderer.render(render.Camera(name="no_such_camera"))


def test_frame_indices_sample_the_log_at_the_playback_rate():
    t = np.arange(0.0, 2.0005, 0.001)  # 2 s at 1 kHz
    rows = video.frame_indices(t, fps=5.0, speed=2.0)  # one frame per 0.4 s of trial
    np.testing.assert_allclose(t[rows], [0.0, 0.4, 0.8, 1.2, 1.6, 2.0], atol=1e-9)
    rows = video.frame_indices(t[:1901], fps=5.0, speed=2.0)  # 1.9 s: the last row is appended
    np.testing.assert_allclose(t[rows], [0.0, 0.4, 0.8, 1.2, 1.6, 1.9], atol=1e-9)


def test_written_video_has_the_expected_number_of_frames(tmp_path):
    from vamm.experiments import run

    run("tracking", tmp_path, trials=1, duration_s=0.6, progress=False, jobs=1)
    gif, strip, count = video.make_video("tracking", tmp_path, fps=10.0, speed=1.0, width=160, height=120)
    # 0.6 s of trial at 10 frames per second of trial: t = 0, 0.1, ..., 0.5 and the last row (0.599 s).
    assert count == 7
    with Image.open(gif) as image:
        assert image.n_frames == count
        assert image.size == (160, 120)
        first = np.asarray(image.convert("RGB"))
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 20
    with Image.open(strip) as image:
        assert image.size[0] > image.size[1]


def test_door_snapshots_are_taken_at_the_phase_boundaries():
    phase = np.array([1] * 5 + [2] * 3 + [3] * 2 + [4] * 4 + [5] * 6, dtype=float)[:, None]
    t = np.arange(len(phase), dtype=float)[:, None] * 0.5
    rows, labels = video.phase_boundaries({"phase": phase, "t": t})
    assert rows == [0, 5, 8, 10, 14, 19]
    assert labels[1].startswith("A/B") and labels[4].startswith("D/E") and labels[-1].startswith("final")


def test_a_valve_log_replays_the_wheel_turned_where_the_library_puts_its_rim():
    import vamm

    q0 = np.asarray(vamm_sim.Simulation.paper_q0())
    log = {"t": np.array([[0.0], [1.0]]), "q": np.vstack([q0, q0]), "valve": np.array([[0.0], [1.2]])}
    replay = video.Replay("valve", log, width=320, height=320)
    still, turned = replay.frames([0, 1])
    changed = np.any(still != turned, axis=2)
    assert changed.sum() > 200
    # The rim's top (the grasp point at 0) left its pixel, and the wheel came to where vamm.Valve turns it.
    valve = vamm.Valve()
    for angle in (0.0, 1.2):
        column, row = project(replay.camera, valve.grasp_position(angle), 320, 320)
        assert changed[int(row) - 3:int(row) + 4, int(column) - 3:int(column) + 4].any(), angle

"""Turning a valve in MuJoCo (beyond the paper, whose contact task is the door): the WMM grasps the rim of
the harness's handwheel (valve.xml: 250 mm, 1.5 N m running friction) and turns it 90 deg open, on the
reference of vamm.ValveTrajectory planned from an *estimated* valve: its rim radius guessed 2 cm too
large (a 290 mm wheel), the hub placed to match the grasp point the robot sees. The planned circle then
leaves the true one by up to 28 mm, and the grasp holds the tool to the true one: compliance has to take
up the difference, as in the door experiment (hinge radius 3 cm off).

The controller reads the joint-torque wrench estimate, tared at rest (as every experiment). Three runs:
  - position control: the same controller fed a zero wrench, so it holds the planned circle stiffly;
  - the paper's fixed admittance (Table 2's nominal gains);
  - the paper's variable admittance (eq. 13-17).
Prints the valve angle reached, the largest force and torque on the grasp (the simulator's ground
truth) while the wheel turns, and the largest gap between the planned and the held grasp point; exits
non-zero unless both admittance runs turn the valve at least 80 deg and the variable law's peak force
is below that of position control.

`--snapshots PATH` also renders the variable law's run at six instants into a PNG strip (offscreen, on
the CPU): examples/media/valve_turn_snapshots.png is `python examples/10_turn_a_valve.py --snapshots
examples/media/valve_turn_snapshots.png`."""

import argparse
import sys

import numpy as np

import vamm
import vamm.sim
from vamm.experiments import common

RADIUS_ERROR = 0.02  # m: the estimate's rim radius against the true 0.125 m
REST, APPROACH, SETTLE, HOLD = 1.0, 1.5, 0.5, 1.0  # s: tare at rest, q0 to pre-grasp, grip, after the turn
TURN = np.radians(90.0)


def estimated_valve():
    """The robot's estimate of the harness's default valve: the grasp point right, the radius not."""
    true = vamm.ValveParameters()
    estimate = vamm.ValveParameters()
    estimate.rim_radius = true.rim_radius + RADIUS_ERROR
    estimate.hub_position = np.asarray(true.hub_position) - np.array([0.0, 0.0, RADIUS_ERROR])
    return vamm.Valve(estimate)


def turn_start(parameters):
    """When the turn begins: after the rest, the approach, the insertion and the grip's settling."""
    return REST + APPROACH + parameters.insert_duration + SETTLE


def reference(trajectory, start, t):
    """EE reference (position, wxyz, twist) at time t: rest, approach, insertion, grip, turn, hold."""
    pregrasp = trajectory.pregrasp_pose()
    if t < REST:
        return start[0], start[1], np.zeros(6)
    if t < REST + APPROACH:
        return vamm.minimum_jerk_pose(start[0], start[1], pregrasp[0], pregrasp[1], t - REST, APPROACH)
    turning = turn_start(trajectory.parameters)
    if t < turning:
        return trajectory.insertion(t - REST - APPROACH)
    return trajectory.turn(t - turning)


def snapshot_instants(parameters):
    """Six labelled instants: rest, pre-grasp, grasp, a third and two thirds of the turn, its end."""
    start, turn = turn_start(parameters), parameters.turn_duration
    return {0.0: "q0", REST + APPROACH: "pre-grasp", start: "grasped", start + turn / 3: "turn 1/3",
            start + 2 * turn / 3: "turn 2/3", start + turn: "turned"}


def run(law, snapshots=None):
    """One run: law is None (position control) or the admittance parameters; returns its metrics, and
    with `snapshots` a list, appends (label, image) at the snapshot instants."""
    config = common.load_config()
    sim = vamm.sim.load("valve", seed=1)
    sim.reset(vamm.sim.Simulation.paper_q0())
    common.calibrate_sensors(sim, config)
    wmm = common.wmm_model(sim, config)
    parameters = vamm.ValveTrajectoryParameters()
    parameters.turn_angle = TURN
    trajectory = vamm.ValveTrajectory(estimated_valve(), parameters)
    truth = vamm.Valve()
    gains = {} if law is None else {"admittance": law}
    controller = vamm.Controller(wmm, base_rows=[0, 1], ee_tracking_gain=config["tracking"]["ee_tracking_gain"],
                                 base_tracking_gain=config["tracking"]["base_tracking_gain"],
                                 joint_limits=common.joint_limits(config), **gains)
    q = sim.measurement.q
    pose = wmm.ee_pose(q)
    start = (pose[:3, 3].copy(), common.quat_from_matrix(pose[:3, :3]))
    controller.reset(*start)
    base_reference = np.asarray(q[:2]).copy()
    sim.set_auto_grasp(True)
    tare = common.JointTorqueTare(config["hand_guiding"]["tare_window_s"])  # at rest, as the experiments tare
    turning = turn_start(parameters)
    end = turning + parameters.turn_duration + HOLD
    dt = sim.control_period
    instants = {int(round(t / dt)): label for t, label in snapshot_instants(parameters).items()}
    renderer = camera = None
    if snapshots is not None:
        from vamm import render

        renderer = render.Renderer(sim, width=320, height=320)
        camera = render.Camera(lookat=[0.7, 0.0, 1.0], distance=1.3, azimuth=40, elevation=-15)
    peak_force = peak_torque = planned_gap = 0.0
    for k in range(int(round(end / dt))):
        t = k * dt
        if renderer is not None and k in instants:
            renderer.set_state(sim)
            snapshots.append((instants[k], renderer.render(camera)))
        m = sim.measurement
        estimate = np.asarray(m.estimated_wrench) if tare.done and law is not None else np.zeros(6)
        tare.update(sim, m, t)
        position, quat, twist = reference(trajectory, start, t)
        status = controller.step(m.q, estimate, position, quat, twist, base_reference, np.zeros(2), dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"controller {status} at t = {t:.3f} s")
        sim.command(controller.command)
        sim.step()
        if t >= turning:
            grasp = np.asarray(sim.measurement.grasp_wrench)
            peak_force = max(peak_force, np.linalg.norm(grasp[:3]))
            peak_torque = max(peak_torque, np.linalg.norm(grasp[3:]))
            planned_gap = max(planned_gap, np.linalg.norm(position - truth.grasp_position(sim.valve_angle)))
    return {"valve_deg": np.degrees(sim.valve_angle), "grasped": sim.grasped, "peak_force_n": peak_force,
            "peak_torque_nm": peak_torque, "planned_gap_mm": 1e3 * planned_gap}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--snapshots", metavar="PATH", help="PNG strip of the variable law's run")
    args = parser.parse_args()
    snapshots = [] if args.snapshots else None
    runs = {"position control": run(None), "fixed admittance": run(vamm.paper_nominal_gains()),
            "variable admittance": run(vamm.paper_variable_parameters(), snapshots)}
    if snapshots:
        from vamm.experiments import video

        labels, frames = zip(*snapshots)
        video.write_strip(list(frames), list(labels), args.snapshots,
                          title="Turning the valve 90 deg under the variable admittance")
    print(f"valve turned {np.degrees(TURN):.0f} deg open, planned on a rim radius "
          f"{1e3 * RADIUS_ERROR:.0f} mm too large")
    print(f"{'run':20s} {'valve/deg':>10s} {'held':>5s} {'peak force/N':>13s} {'peak torque/N m':>16s} "
          f"{'plan gap/mm':>12s}")
    for name, r in runs.items():
        print(f"{name:20s} {r['valve_deg']:10.1f} {str(r['grasped']):>5s} {r['peak_force_n']:13.1f} "
              f"{r['peak_torque_nm']:16.2f} {r['planned_gap_mm']:12.1f}")
    stiff, fixed, variable = runs.values()
    ok = (fixed["valve_deg"] >= 80.0 and variable["valve_deg"] >= 80.0 and fixed["grasped"] and variable["grasped"]
          and variable["peak_force_n"] < stiff["peak_force_n"])
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

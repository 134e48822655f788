"""Hand guiding into a joint stop in MuJoCo (beyond the paper). An operator's hand (the harness's
spring-damper, 8000 N/m and 60 N s/m) pulls the tool PULL m outwards over PULL_TIME s under the paper's
variable admittance, while the base reference holds. Joint 4 has a soft stop 0.3 rad below its angle at q0
(vamm.Chain.with_position_limits, as examples/08_joint_limits.py), which the pull takes the elbow through. The
controller reads the simulator's true tool wrench, as from an ideal wrist force sensor, so that only the
limits differ between the three runs:
  - no limits: joint 4 passes the stop, the tool follows the hand;
  - vamm.JointPositionLimits with LimitHandling.SCALE: joint 4 brakes to its margin, and with it the whole
    EE level, so the tool lags the hand and the hand's spring pulls harder. The harness's joint servos are
    proportional velocity loops (kv, wmm.xml) that hold no position: under that pull joint 4 creeps on
    through its margin with a zero command;
  - the same with LimitHandling.SATURATE_IN_NULL_SPACE: joint 4 is held at its bound and the wheels and
    the other joints carry the EE: the tool keeps following, the pull stays as without limits, and the
    base, the lower priority, gives way.
Prints the least joint 4 angle against the stop, the operator's peak force, how far the tool and the base
moved; exits non-zero unless saturation keeps joint 4 off the stop (which the run without limits passes)
and leaves the operator a lower peak force than scaling."""

import importlib
import sys

import numpy as np

import vamm
import vamm.sim

# The soft stop, the robot's model with it and the three runs, from examples/08_joint_limits.py beside this.
STOP_EXAMPLE = importlib.import_module("08_joint_limits")
MARGIN = STOP_EXAMPLE.MARGIN
PULL, PULL_START, PULL_TIME, DURATION = 0.2, 0.5, 3.0, 5.0  # m, s, s, s: a slow, steady pull


def run(stop, **options):
    sim = vamm.sim.load("hand_guiding", seed=1)
    sim.reset(vamm.sim.Simulation.paper_q0())
    wmm = STOP_EXAMPLE.wmm_with_joint4_stop(sim, stop)
    controller = vamm.Controller(wmm, vamm.paper_variable_parameters(), base_rows=[0, 1], **options)
    q = sim.measurement.q
    pose = wmm.ee_pose(q)
    start, quat = pose[:3, 3].copy(), vamm.quat_from_rotation_matrix(pose[:3, :3])
    controller.reset(start, quat)
    hand = vamm.sim.OperatorParameters()
    hand.displacement = PULL * np.array([np.cos(q[2]), np.sin(q[2]), 0.0])  # outwards, along the base's x
    hand.start_time, hand.duration, hand.release_time = PULL_START, PULL_TIME, DURATION + 1.0
    sim.attach_operator(hand)
    tool0 = np.asarray(sim.tool_pose[0]).copy()
    base0 = np.asarray(q[:2]).copy()
    dt = sim.control_period
    least_joint4, peak_force = np.inf, 0.0
    for k in range(int(round(DURATION / dt))):
        m = sim.measurement
        status = controller.step(m.q, m.true_wrench, start, quat, np.zeros(6), base0, np.zeros(2), dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"controller {status} at t = {k * dt:.3f} s")
        sim.command(controller.command)
        sim.step()
        least_joint4 = min(least_joint4, sim.q[6])
        peak_force = max(peak_force, np.linalg.norm(sim.measurement.applied_wrench[:3]))
    followed = np.linalg.norm(np.asarray(sim.tool_pose[0]) - tool0)
    base_moved = np.linalg.norm(np.asarray(sim.base_pose[:2]) - base0)
    return least_joint4, peak_force, followed, base_moved


def main():
    stop, runs = STOP_EXAMPLE.three_runs(run)
    print(f"joint 4's stop at {stop:.3f} rad, margin {MARGIN} rad; the hand pulls {PULL} m out, base held")
    print(f"{'run':18s} {'least q4 - stop/rad':>20s} {'peak force/N':>13s} {'tool moved/mm':>14s} "
          f"{'base moved/mm':>14s}")
    for name, (least, force, followed, base) in runs.items():
        print(f"{name:18s} {least - stop:20.4f} {force:13.1f} {1e3 * followed:14.1f} {1e3 * base:14.1f}")
    off, scaled, saturated = runs.values()
    ok = off[0] < stop and saturated[0] > stop and saturated[1] < scaled[1]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

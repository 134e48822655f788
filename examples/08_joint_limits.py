"""Joint position limits in MuJoCo (beyond the paper): a soft stop for joint 4 set 0.3 rad below its
angle at the paper's q0, inside the Gen3's hardware range (vamm.Chain.with_position_limits). The
EE reference reaches 0.2 m outwards at 0.1 m/s while the base reference holds, which would take the elbow
through that stop. Three runs of the velocity-servoed robot:
  - no limits: joint 4 passes the stop;
  - vamm.JointPositionLimits with LimitHandling.SCALE: joint 4 brakes to its margin and the EE task
    slows down (the levels are scaled);
  - the same with LimitHandling.SATURATE_IN_NULL_SPACE: joint 4 is held at its bound and the other
    joints and the wheels carry the EE task; the base task, the lower priority, gives way.
Prints the least joint 4 angle against the stop, and the largest EE and base errors; exits non-zero
unless the limited runs keep joint 4 off the stop and the saturation keeps the EE closer to its path."""

import sys

import numpy as np

import vamm
import vamm.sim
from vamm.experiments import common

STOP_BELOW_Q0 = 0.3  # rad
MARGIN = 0.02  # rad: room for the servos' lag past the bound (they overshoot the margin by 3-6 mrad here)
DECELERATION = 2.0  # rad/s^2, a fraction of what the Gen3's actuators give (39 N m on joint 4)
DURATION, REACH_SPEED, REACH = 3.0, 0.1, 0.2  # s, m/s, m


def wmm_with_joint4_stop(sim, lower):
    """The controller's model of the robot with joint 4's lower stop at `lower` (a soft stop)."""
    arm = vamm.Chain.gen3(sim.geometry.tool_length)
    lower_limits = np.asarray(arm.lower_limits)
    lower_limits[3] = lower
    narrowed = arm.with_position_limits(lower_limits, arm.upper_limits)
    return common.wmm_model(sim, common.load_config(), narrowed)


def run(stop, **options):
    sim = vamm.sim.load("hand_guiding", seed=1)
    sim.reset(vamm.sim.Simulation.paper_q0())
    wmm = wmm_with_joint4_stop(sim, stop)
    controller = vamm.Controller(wmm, base_rows=[0, 1], **options)
    q = sim.measurement.q
    pose = wmm.ee_pose(q)
    start, quat = pose[:3, 3].copy(), vamm.quat_from_rotation_matrix(pose[:3, :3])
    controller.reset(start, quat)
    direction = np.array([np.cos(q[2]), np.sin(q[2]), 0.0])
    base_reference = np.asarray(q[:2]).copy()
    dt = sim.control_period
    least_joint4, ee_error, base_error = np.inf, 0.0, 0.0
    for k in range(int(round(DURATION / dt))):
        t = k * dt
        reference = start + REACH_SPEED * min(t, REACH / REACH_SPEED) * direction
        speed = REACH_SPEED if t < REACH / REACH_SPEED else 0.0
        twist = np.concatenate([speed * direction, np.zeros(3)])
        status = controller.step(sim.measurement.q, np.zeros(6), reference, quat, twist, base_reference,
                                 np.zeros(2), dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"controller {status} at t = {t:.3f} s")
        sim.command(controller.command)
        sim.step()
        least_joint4 = min(least_joint4, sim.q[6])
        ee_error = max(ee_error, np.linalg.norm(sim.tool_pose[0] - reference))
        base_error = max(base_error, np.linalg.norm(np.asarray(sim.base_pose[:2]) - base_reference))
    return least_joint4, ee_error, base_error


def three_runs(run):
    """The stop, and run(stop, **options) without limits, with them scaled and with them saturated."""
    stop = float(vamm.gen3_q0()[3] - STOP_BELOW_Q0)
    limits = vamm.JointPositionLimits(deceleration=DECELERATION, margin=MARGIN)
    return stop, {
        "no limits": run(stop),
        "limits, scaled": run(stop, joint_limits=limits),
        "limits, saturated": run(stop, joint_limits=limits,
                                 limit_handling=vamm.LimitHandling.SATURATE_IN_NULL_SPACE),
    }


def main():
    stop, runs = three_runs(run)
    print(f"joint 4's stop at {stop:.3f} rad, margin {MARGIN} rad; EE reaches {REACH} m out, base held")
    print(f"{'run':18s} {'least q4 - stop/rad':>20s} {'EE error max/mm':>16s} {'base error max/mm':>18s}")
    for name, (least, ee, base) in runs.items():
        print(f"{name:18s} {least - stop:20.4f} {1e3 * ee:16.2f} {1e3 * base:18.2f}")
    off, scaled, saturated = runs.values()
    ok = off[0] < stop and scaled[0] > stop and saturated[0] > stop and saturated[1] < scaled[1]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

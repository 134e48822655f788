"""Turning a valve in MuJoCo (beyond the paper, whose contact task is the door): the WMM grasps the rim of
the harness's handwheel (valve.xml: 250 mm, 1.5 N m running friction) and turns it 90 deg open, on the
reference of vamm.ValveTrajectory planned from an *estimated* valve: its rim radius guessed 2 cm too
large (a 290 mm wheel), the hub placed to match the grasp point the robot sees. The planned circle then
leaves the true one by up to 28 mm, and the grasp holds the tool to the true one: compliance has to take
up the difference, as in the door experiment (hinge radius 3 cm off). The gripper closes at the end of
the insertion; its grip holds by friction up to 235 N (grasp.xml) and slips above that.

The controller reads the joint-torque wrench estimate, tared at rest (as every experiment). Three runs,
one trial of `python -m vamm.experiments valve` (vamm.experiments.valve.turn) on the nominal valve:
  - position control: the same controller fed a zero wrench, so it holds the planned circle stiffly;
  - the paper's fixed admittance (Table 2's nominal gains);
  - the paper's variable admittance (eq. 13-17).
Prints the valve angle reached, whether the grip slipped, the largest force and torque on the grasp (the
simulator's ground truth) from the grasp on, and the largest gap between the planned and the held grasp
point; exits non-zero unless both admittance runs keep the grasp and turn the valve at least 72 deg (the
config's success_turn_fraction of the plan), and the variable law's peak force is below that of position
control.

`--snapshots PATH` also renders the variable law's run at six instants into a PNG strip (offscreen, on
the CPU, replayed from its log): examples/media/valve_turn_snapshots.png is `python
examples/10_turn_a_valve.py --snapshots examples/media/valve_turn_snapshots.png`."""

import argparse
import sys

import numpy as np

from vamm.experiments import common, valve

FRICTION = 1.5  # N m: valve.xml's running friction
RADIUS_ERROR = 0.02  # m: the estimate's rim radius against the true 0.125 m


def snapshot_instants(vc):
    """Six labelled instants: rest, pre-grasp, grasp, a third and two thirds of the turn, its end."""
    start, turn = valve.turn_start(vc), vc["turn_duration_s"]
    return {0.0: "q0", vc["rest_s"] + vc["approach_s"]: "pre-grasp", start: "grasped", start + turn / 3: "turn 1/3",
            start + 2 * turn / 3: "turn 2/3", start + turn: "turned"}


def write_snapshots(log, vc, path):
    from vamm.experiments import video

    replay = video.Replay("valve", log, width=320, height=320)
    instants = snapshot_instants(vc)
    rows = [int(np.searchsorted(replay.times, t)) for t in instants]
    video.write_strip(replay.frames(rows), list(instants.values()), path,
                      title="Turning the valve 90 deg under the variable admittance")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--snapshots", metavar="PATH", help="PNG strip of the variable law's run")
    args = parser.parse_args()
    config = common.load_config()
    vc = config["valve"]
    runs, logs = {}, {}
    for law in valve.LAWS:
        runs[law], logs[law] = valve.turn(config, law, seed=1, friction_nm=FRICTION, radius_error_m=RADIUS_ERROR)
    if args.snapshots:
        write_snapshots(logs["variable"], vc, args.snapshots)
    print(f"valve turned {vc['turn_deg']:.0f} deg open, planned on a rim radius {1e3 * RADIUS_ERROR:.0f} mm too large")
    print(f"{'run':36s} {'valve/deg':>10s} {'slipped':>8s} {'peak force/N':>13s} {'peak torque/N m':>16s} "
          f"{'plan gap/mm':>12s}")
    for law, r in runs.items():
        print(f"{valve.LAW_NAMES[law]:36s} {r['valve_deg']:10.1f} {str(r['slipped']):>8s} {r['peak_force_n']:13.1f} "
              f"{r['peak_torque_nm']:16.2f} {r['planned_gap_mm']:12.1f}")
    stiff, fixed, variable = (runs[law] for law in valve.LAWS)
    ok = fixed["success"] and variable["success"] and variable["peak_force_n"] < stiff["peak_force_n"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

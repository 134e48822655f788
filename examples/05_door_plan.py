"""The door-opening plan of Sec. 4.3 for the three obstacle scenarios (Fig. 15: a 0.3 m box shifted by
0.4 m in +y each time): base path, phases A-E with their durations, base travel and least clearance,
then a run of the sequencer against an ideal robot. Exits non-zero unless every scenario plans, keeps
its margin and finishes phase E."""

import sys

import numpy as np

import vamm

# The Gen3 tool at q0 on the simulated base; quaternion [w, x, y, z] of tool z along +x, tool x down.
EE_POSITION = np.array([0.738, -0.025, 1.195])
EE_ORIENTATION = np.array([np.sqrt(0.5), 0.0, np.sqrt(0.5), 0.0])
PHASES = [vamm.DoorPhase.AVOID, vamm.DoorPhase.APPROACH, vamm.DoorPhase.GRASP, vamm.DoorPhase.PRESS,
          vamm.DoorPhase.PUSH]


def run_scenario(index):
    door = vamm.Door()
    sequencer = vamm.DoorSequencer(door)
    box = vamm.GroundBox([0.7, -0.35 + 0.4 * index], [0.15, 0.15])
    sequencer.add_obstacle(box)
    status = sequencer.plan(EE_POSITION, EE_ORIENTATION, [0.0, 0.0, 0.0])
    print(f"scenario {index + 1}: box at ({box.center[0]:.2f}, {box.center[1]:.2f}), plan {status}")
    if not status.ok:
        return False
    path = sequencer.base_path
    print("  base path:", " ".join(f"({x:.3f}, {y:.3f})" for x, y in path.waypoints))
    print(f"  length {path.length:.3f} m in {path.duration:.2f} s, least clearance "
          f"{path.minimum_clearance:.3f} m (margin {path.parameters.clearance_margin:.3f} m)")
    for phase in PHASES:
        print(f"  {phase.letter} {str(phase):<8} nominal {sequencer.nominal_duration(phase):5.2f} s")
    grasp_point = door.grasp_position(0.0, 0.0)
    bases = []
    while not sequencer.finished and sequencer.time < 120.0:
        engaged = np.linalg.norm(sequencer.ee_position - grasp_point) < 0.01
        released = door.lever_past_release(sequencer.lever_reference)
        if not sequencer.update(2e-3, engaged, released).ok:
            return False
        bases.append(sequencer.base_pose)
    bases = np.array(bases)
    travel = bases.max(axis=0) - np.minimum(bases.min(axis=0), 0.0)
    print(f"  run: {sequencer.phase} after {sequencer.time:.2f} s, base travel {travel[0]:.3f} m in x, "
          f"{travel[1]:.3f} m in y, door at {np.degrees(sequencer.door_reference):.1f} deg")
    return (sequencer.phase == vamm.DoorPhase.DONE
            and path.minimum_clearance >= path.parameters.clearance_margin - 1e-9)


def main():
    results = [run_scenario(i) for i in range(3)]
    print("all scenarios planned and completed" if all(results) else "FAILED")
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())

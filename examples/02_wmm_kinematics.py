"""Kinematics of the paper's WMM: a Kinova Gen3 (loaded from its URDF) on a mecanum base at the initial
configuration q0 of Sec. 4.1. Prints the EE pose (compare x_e0 = [0.538, -0.0246, 0.895] m, tool z
along +x), the eq. 1 Jacobian J = [J_qb G, J_m] (6 x 11) and the eq. 3 base-task Jacobian [G_b, 0]
(2 x 11). Exits non-zero unless the EE is at x_e0 and J v matches a finite difference of the motion."""

import pathlib
import sys

import numpy as np

import vamm

URDF = pathlib.Path(__file__).resolve().parents[1] / "sim" / "models" / "gen3" / "gen3.urdf"


def main():
    arm = vamm.Chain.from_urdf(str(URDF), "base_link", "tool_frame")
    base = vamm.MecanumBase(r=0.0759, lx=0.319, ly=0.2755)
    wmm = vamm.MobileManipulator(base, arm)  # arm base at the world origin height, as the paper's x_e0

    q0 = np.concatenate([np.zeros(3), vamm.gen3_q0()])
    pose = wmm.ee_pose(q0)
    np.set_printoptions(precision=3, suppress=True, linewidth=140)
    print("EE position at q0:", pose[:3, 3], "m")
    print("EE z axis at q0:  ", pose[:3, 2])
    print("J = [J_qb G, J_m] (eq. 1):\n", wmm.ee_jacobian(q0))
    print("[G_b, 0] for base rows x, y (eq. 3):\n", wmm.base_task_jacobian(q0, rows=[0, 1]))

    v = np.array([1.0, -0.5, 0.8, 0.2, 0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.05])
    q_dot = wmm.coordinate_rates(q0, v)
    h = 1e-6
    plus, minus = wmm.ee_pose(q0 + h * q_dot), wmm.ee_pose(q0 - h * q_dot)
    linear = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
    turn = plus[:3, :3] @ minus[:3, :3].T
    angular = np.array([turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0], turn[1, 0] - turn[0, 1]]) / (4 * h)
    mismatch = np.max(np.abs(wmm.ee_jacobian(q0) @ v - np.concatenate([linear, angular])))
    print(f"max |J v - finite difference| = {mismatch:.2e}")

    at_x_e0 = np.allclose(pose[:3, 3], [0.538, -0.025, 0.895], atol=1e-3) and abs(pose[0, 2] - 1.0) < 1e-9
    return 0 if at_x_e0 and mismatch < 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())

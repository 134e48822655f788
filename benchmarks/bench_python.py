#!/usr/bin/env python3
"""One controller cycle from Python: through the vamm bindings against a plain numpy implementation
of the same equations on the same robot (the Gen3 on the mecanum base of sim/models/wmm.xml).

The numpy reference is written from the paper and the library's documented conventions, not from the
bindings: Gen3 kinematics read from the URDF, J = [J_qb G, J_m] (eq. 1) and [G_b, 0] (eq. 3), the
variable admittance (eq. 10-17, 22) integrated by the trapezoidal rule, the PD task velocities (eq. 9)
and the two-level resolution of eq. 5-6 with adaptive damping on both levels and velocity limits.
Both run the same sequence of cycles from the same state; their commands must agree before either
is timed. Prints both times and the ratio; --out writes them as JSON for performance_table.py.
"""
import argparse
import json
import pathlib
import sys
import timeit
import xml.etree.ElementTree as ElementTree

import numpy as np

SOURCE_DIR = pathlib.Path(__file__).resolve().parent.parent
URDF = SOURCE_DIR / "sim" / "models" / "gen3" / "gen3.urdf"

# The operating point of the C++ benchmarks (benchmarks/fixture.hpp).
WHEEL_RADIUS, HALF_LENGTH, HALF_WIDTH = 0.0762, 0.25, 0.24
MOUNT_XYZ, MOUNT_YAW = np.array([0.20, 0.0, 0.30]), 0.0
WHEEL_SPEED_LIMIT = 20.0
TOOL_LENGTH = 0.12
Q = np.array([0.4, -0.3, 0.7, 0.3, 0.5, -0.4, 1.2, 0.6, 0.8, -0.2])
EE_TWIST = np.array([0.05, -0.03, 0.02, 0.05, -0.08, 0.1])
WRENCH = np.array([12.0, -6.0, 3.0, 0.8, -0.4, 0.3])
BASE_RATE = np.array([0.1, -0.05])
DT = 1e-3
EE_TRACKING_GAIN, BASE_TRACKING_GAIN = 40.0, 20.0
EE_DAMPING, BASE_DAMPING = (0.01, 0.05), (0.01, 0.02)  # (threshold, max damping) of eq. 5, both sides

# Table 2 and Sec. 4.3 of the paper: the nominal gains and the variable law's shaping.
NOMINAL = {
    "translational": {"mass": np.array([400.0, 400, 300]), "damping": np.array([800.0, 800, 600]),
                      "stiffness": np.array([1600.0, 1600, 1200])},
    "rotational": {"mass": np.full(3, 3.0), "damping": np.full(3, 5.0), "stiffness": np.full(3, 10.0)},
}
SHAPING = {"translational": (80.0, 100.0, 50.0, 100.0), "rotational": (1.0, 50.0, 30.0, 1.0)}  # xi, b1, b2, b_min
GAMMA, ALPHA_TIME_CONSTANT = 0.5, 0.02


# --- quaternions [w, x, y, z] (eq. 7, 8, 11, 12) ---------------------------------------------------
def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def cross(a, b):
    """a x b of 3-vectors; np.cross is written for arrays of vectors and costs ten times as much here."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def quat_mul(a, b):
    w = a[0] * b[0] - a[1:] @ b[1:]
    return np.concatenate(([w], a[0] * b[1:] + b[0] * a[1:] + cross(a[1:], b[1:])))


def quat_conjugate(q):
    return np.array([q[0], -q[1], -q[2], -q[3]])


def quat_exp(v):
    angle = np.linalg.norm(v)
    half = 0.5 * angle
    sinc_half = 0.5 - half * half / 12.0 if angle < 1e-4 else np.sin(half) / angle
    return np.concatenate(([np.cos(half)], sinc_half * v))


def quat_E(q):
    return q[0] * np.eye(3) - skew(q[1:])


def quat_rotate(q, v):
    return quat_mul(quat_mul(q, np.concatenate(([0.0], v))), quat_conjugate(q))[1:]


def quat_from_matrix(r):
    w = 0.5 * np.sqrt(max(1.0 + np.trace(r), 1e-300))
    if w > 1e-3:
        return np.array([w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w)])
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = np.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k]) * 2
    q = np.zeros(4)
    q[0] = (r[k, j] - r[j, k]) / s
    q[1 + i], q[1 + j], q[1 + k] = 0.25 * s, (r[j, i] + r[i, j]) / s, (r[k, i] + r[i, k]) / s
    return q


def orientation_error(q_d, q):
    """eq. 8, short way: the vector part of q_d (x) q^-1 with eta >= 0."""
    dq = quat_mul(q_d, quat_conjugate(q))
    return -dq[1:] if dq[0] < 0 else dq[1:]


def from_euler_xyz(a, b, c):
    return quat_from_matrix(rpy_matrix(a, b, c))


# --- kinematics --------------------------------------------------------------------------------------
def rpy_matrix(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1.0]])
    ry = np.array([[cp, 0, sp], [0, 1.0, 0], [-sp, 0, cp]])
    rx = np.array([[1.0, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def homogeneous(rotation, translation):
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rotation, translation
    return t


def axis_rotation(axis, angle):
    k = skew(axis)
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def read_gen3(urdf_path):
    """Joint origins and axes from base_link to end_effector_link; fixed joints folded forward."""
    joints = {j.find("child").get("link"): j for j in ElementTree.parse(urdf_path).getroot().iter("joint")}
    chain, link = [], "end_effector_link"
    while link in joints:
        chain.append(joints[link])
        link = joints[link].find("parent").get("link")
    moving, pending = [], np.eye(4)
    for joint in reversed(chain):
        origin = joint.find("origin")
        xyz = np.array([float(x) for x in origin.get("xyz", "0 0 0").split()])
        rpy = [float(x) for x in origin.get("rpy", "0 0 0").split()]
        transform = pending @ homogeneous(rpy_matrix(*rpy), xyz)
        if joint.get("type") == "fixed":
            pending = transform
            continue
        axis = np.array([float(x) for x in joint.find("axis").get("xyz").split()])
        limit = joint.find("limit")
        moving.append((transform, axis / np.linalg.norm(axis), float(limit.get("velocity"))))
        pending = np.eye(4)
    tool = pending @ homogeneous(np.eye(3), [0.0, 0.0, TOOL_LENGTH])
    return moving, tool


class NumpyWmm:
    def __init__(self, urdf_path):
        self.joints, self.tool = read_gen3(urdf_path)
        self.mount = homogeneous(rpy_matrix(0, 0, MOUNT_YAW), MOUNT_XYZ)
        l = HALF_LENGTH + HALF_WIDTH
        self.body_from_wheels = WHEEL_RADIUS / 4 * np.array(
            [[1.0, 1, 1, 1], [-1, 1, -1, 1], [-1 / l, 1 / l, 1 / l, -1 / l]])
        self.limits = np.concatenate((np.full(4, WHEEL_SPEED_LIMIT), [j[2] for j in self.joints]))

    def update(self, q):
        """EE pose (world), J = [J_qb G, J_m] (eq. 1) and the base task Jacobian [G_b, 0] (eq. 3)."""
        pose, axes, points = np.eye(4), [], []
        for (origin, axis, _), angle in zip(self.joints, q[3:]):
            pose = pose @ origin
            axes.append(pose[:3, :3] @ axis)
            pose[:3, :3] = pose[:3, :3] @ axis_rotation(axis, angle)
            points.append(pose[:3, 3].copy())
        tool = pose @ self.tool
        base = homogeneous(rpy_matrix(0, 0, q[2]), [q[0], q[1], 0.0])
        root = base @ self.mount
        ee = root @ tool
        arm = np.array([np.concatenate((cross(z, tool[:3, 3] - p), z)) for z, p in zip(axes, points)]).T
        j_q = np.zeros((6, 10))
        lever = ee[:3, 3] - base[:3, 3]
        j_q[0, 0] = j_q[1, 1] = j_q[5, 2] = 1.0
        j_q[0, 2], j_q[1, 2] = -lever[1], lever[0]
        j_q[:3, 3:] = root[:3, :3] @ arm[:3]
        j_q[3:, 3:] = root[:3, :3] @ arm[3:]
        g = rpy_matrix(0, 0, q[2]) @ self.body_from_wheels
        jacobian = np.hstack((j_q[:, :3] @ g, j_q[:, 3:]))
        base_jacobian = np.zeros((2, 11))
        base_jacobian[:, :4] = g[:2]
        return ee, jacobian, base_jacobian


# --- variable admittance (eq. 10-17, 22), trapezoidal rule ------------------------------------------
class NumpyAdmittance:
    def __init__(self):
        self.reset()

    def reset(self):
        self.gains = {part: {k: v.copy() for k, v in g.items()} for part, g in NOMINAL.items()}
        self.compliance = {"translational": 1.0, "rotational": 1.0}
        self.position, self.orientation, self.twist = np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(6)

    def adapt(self, drive, dt):
        blend = -np.expm1(-dt / ALPHA_TIME_CONSTANT)
        for part, force, velocity in (("translational", drive[:3], self.twist[:3]),
                                      ("rotational", drive[3:], self.twist[3:])):
            xi, beta1, beta2, b_min = SHAPING[part]
            nominal, g = NOMINAL[part], self.gains[part]
            self.compliance[part] += blend * (xi / (xi + force @ force) - self.compliance[part])  # eq. 13
            alpha = 1.0 - self.compliance[part]
            stiffness_target = self.compliance[part] * nominal["stiffness"]  # eq. 14
            damping = nominal["damping"] - (alpha * beta1 * np.abs(velocity) + beta2 * np.abs(force))  # eq. 15
            g["damping"] = np.maximum(damping, b_min)  # eq. 16
            mass_target = nominal["mass"] * g["damping"] / nominal["damping"]  # eq. 17
            active = nominal["stiffness"] > 0
            stiffness_step = 2 * GAMMA * dt * (g["stiffness"][active].min() if active.any() else 0.0)
            g["stiffness"] = np.minimum(stiffness_target, g["stiffness"] + stiffness_step)  # eq. 22
            g["mass"] = np.minimum(mass_target, g["mass"] + 2 * GAMMA * dt * b_min)  # eq. 22

    def step(self, reference_position, reference_orientation, reference_twist, wrench, dt):
        self.adapt(wrench, dt)
        t, r = self.gains["translational"], self.gains["rotational"]
        v0 = self.twist[:3]
        mean_linear = (wrench[:3] - t["stiffness"] * self.position + 2 / dt * t["mass"] * v0) / (
            2 / dt * t["mass"] + t["damping"] + dt / 2 * t["stiffness"])
        w0, dq0 = self.twist[3:], self.orientation
        denominator = 2 / dt * r["mass"] + r["damping"] + dt / 2 * r["stiffness"]
        known = wrench[3:] + 2 / dt * r["mass"] * w0
        mean_angular = np.zeros(3)
        for _ in range(3):  # the spring of eq. 11 at the step's midpoint orientation
            midpoint = quat_mul(quat_exp(dt / 2 * mean_angular), dq0)
            spring = 2 * quat_E(midpoint).T @ (r["stiffness"] * midpoint[1:])
            mean_angular = (known - spring + dt / 2 * r["stiffness"] * mean_angular) / denominator
        self.position = self.position + dt * mean_linear
        next_orientation = quat_mul(quat_exp(dt * mean_angular), dq0)
        self.orientation = next_orientation / np.linalg.norm(next_orientation)
        self.twist = 2 * np.concatenate((mean_linear, mean_angular)) - self.twist
        q_r = reference_orientation / np.linalg.norm(reference_orientation)
        orientation = quat_mul(self.orientation, q_r)
        twist = np.concatenate((reference_twist[:3] + self.twist[:3],
                                quat_rotate(self.orientation, reference_twist[3:]) + self.twist[3:]))
        return reference_position + self.position, orientation / np.linalg.norm(orientation), twist


# --- prioritized resolution (eq. 5, 6) -----------------------------------------------------------
def smallest_eigenvalue_from_inverse(inverse, squarings=6):
    """Lower bound tr(W^k)^(-1/k) of lambda_min from W = S^-1, k = 2^squarings."""
    trace = np.trace(inverse)
    power, inverse_root, exponent = inverse / trace, trace, 0.5
    for m in range(squarings):
        frobenius2 = np.sum(power * power)
        inverse_root *= frobenius2 ** exponent
        exponent *= 0.5
        if m + 1 < squarings:
            power = power @ power / frobenius2
    return 1.0 / inverse_root


def damped_pseudo_inverse(a, threshold, max_damping):
    gram = a @ a.T
    inverse = np.linalg.inv(gram)
    sigma = np.sqrt(smallest_eigenvalue_from_inverse(inverse))
    damping2 = (1 - (sigma / threshold) ** 2) * max_damping ** 2 if sigma < threshold else 0.0
    if damping2 > 0:
        inverse = np.linalg.inv(gram + damping2 * np.eye(len(gram)))
    return a.T @ inverse


def prioritized(levels, limits):
    velocity, projector, contributions = np.zeros(len(limits)), np.eye(len(limits)), []
    for jacobian, task_velocity, (threshold, max_damping) in levels:
        projected = jacobian @ projector
        projected_pinv = projector @ damped_pseudo_inverse(projected, threshold, max_damping)
        contributions.append(projected_pinv @ (task_velocity - jacobian @ velocity))
        velocity = velocity + contributions[-1]
        projector = projector - projected_pinv @ projected
    if np.all(np.abs(velocity) <= limits):
        return velocity
    for k in range(len(contributions) - 1, -1, -1):  # the lowest level yields first
        above = sum(contributions[:k], np.zeros(len(limits)))
        if k == 0 or np.all(np.abs(above) <= limits):
            step, scale = contributions[k], 1.0
            for i in np.nonzero(step)[0]:
                scale = min(scale, (np.copysign(limits[i], step[i]) - above[i]) / step[i])
            return np.clip(above + max(scale, 0.0) * step, -limits, limits)
    return velocity


class NumpyController:
    def __init__(self, urdf_path):
        self.wmm = NumpyWmm(urdf_path)
        self.admittance = NumpyAdmittance()

    def step(self, q, wrench, reference_position, reference_orientation, reference_twist, base_reference,
             base_rate, dt):
        ee, jacobian, base_jacobian = self.wmm.update(q)
        position, orientation, twist = self.admittance.step(reference_position, reference_orientation,
                                                            reference_twist, wrench, dt)
        ee_error = np.concatenate((position - ee[:3, 3], orientation_error(orientation, quat_from_matrix(ee[:3, :3]))))
        ee_velocity = twist + EE_TRACKING_GAIN * ee_error  # eq. 9
        base_velocity = base_rate + BASE_TRACKING_GAIN * (base_reference - q[:2])
        return prioritized([(jacobian, ee_velocity, EE_DAMPING), (base_jacobian, base_velocity, BASE_DAMPING)],
                           self.wmm.limits)


# --- the bindings ---------------------------------------------------------------------------------
def binding_controller(vamm):
    """The same controller through the bindings: the Gen3 on the mecanum base, variable gains."""
    arm = vamm.Chain.gen3(TOOL_LENGTH)
    base = vamm.MecanumBase(WHEEL_RADIUS, HALF_LENGTH, HALF_WIDTH)
    wmm = vamm.MobileManipulator(base, arm, mount_xyz=MOUNT_XYZ, mount_yaw=MOUNT_YAW,
                                 wheel_speed_limit=WHEEL_SPEED_LIMIT)
    if not hasattr(vamm, "Controller"):
        sys.exit("vamm has no Controller binding: nothing to compare")
    return vamm.Controller(wmm, vamm.paper_variable_parameters(), ee_damping=vamm.AdaptiveDamping(*EE_DAMPING),
                           base_damping=vamm.AdaptiveDamping(*BASE_DAMPING))


def scenario(ee_pose):
    """The reference of the C++ benchmark: a little ahead of the tool, turned by a few degrees."""
    reference_position = ee_pose[:3, 3] + np.array([0.01, -0.005, 0.003])
    reference_orientation = quat_mul(quat_from_matrix(ee_pose[:3, :3]), from_euler_xyz(0.02, -0.03, 0.05))
    base_reference = Q[:2] + np.array([0.02, 0.01])
    return reference_position, reference_orientation, base_reference


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=pathlib.Path, help="write the results as JSON here")
    parser.add_argument("--cycles", type=int, default=20, help="cycles compared before timing")
    parser.add_argument("--repeat", type=int, default=5, help="timing repetitions (the best is kept)")
    arguments = parser.parse_args()
    import vamm

    reference = NumpyController(URDF)
    ee_pose, _, _ = reference.wmm.update(Q)
    reference_position, reference_orientation, base_reference = scenario(ee_pose)
    binding = binding_controller(vamm)
    binding.reset(reference_position, reference_orientation)
    arguments_of_step = (Q, WRENCH, reference_position, reference_orientation, EE_TWIST, base_reference,
                         BASE_RATE, DT)

    worst = 0.0
    for cycle in range(arguments.cycles):
        expected = reference.step(*arguments_of_step)
        status = binding.step(*arguments_of_step)
        if status != vamm.Status.OK:
            sys.exit(f"binding step {cycle} returned {status}")
        difference = np.max(np.abs(np.asarray(binding.command) - expected))
        worst = max(worst, difference / (1.0 + np.max(np.abs(expected))))
    if not worst < 1e-9:
        sys.exit(f"bindings and numpy disagree: relative difference {worst:.3g}")

    def per_call(function, number):
        return min(timeit.repeat(function, number=number, repeat=arguments.repeat)) / number

    binding_s = per_call(lambda: binding.step(*arguments_of_step), 2000)
    numpy_s = per_call(lambda: reference.step(*arguments_of_step), 200)
    results = {"binding_us": binding_s * 1e6, "numpy_us": numpy_s * 1e6, "ratio": numpy_s / binding_s,
               "agreement": worst, "numpy": np.__version__, "python": sys.version.split()[0]}
    print(f"commands agree over {arguments.cycles} cycles (relative difference {worst:.2g})")
    print(f"controller step through the bindings: {results['binding_us']:8.2f} us")
    print(f"plain numpy implementation:           {results['numpy_us']:8.2f} us")
    print(f"ratio numpy / bindings:               {results['ratio']:8.1f}x")
    if arguments.out:
        arguments.out.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()

"""Sec. 4.2 rerun from Python: dual-trajectory tracking of the EE and the mobile base by eq. 6 at 1 kHz
over two cycles (40 s), scenario 1 (R_e = R_b = 0.05 m) and scenario 2 (R_e = R_b = 0.1 m), printed as
Table 1 with the peak joint speeds. Exits non-zero unless scenario 1 beats Table 1 and scenario 2 keeps
the EE within 0.7 mm while the base yields by centimetres, every joint within its velocity limit."""

import sys

import numpy as np

import vamm


def quat_from_matrix(R):
    w = 0.5 * np.sqrt(max(1.0 + np.trace(R), 0.0))
    return np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])


def run(radius_ee, radius_base, duration=40.0, dt=1e-3):
    r = 0.0759  # a Ridgeback-class mecanum base, wheels limited to 1.1 m/s rim speed
    wmm = vamm.MobileManipulator(vamm.MecanumBase(r=r, lx=0.319, ly=0.2755), vamm.Chain.gen3(),
                                 wheel_speed_limit=1.1 / r)
    q = np.concatenate([np.zeros(3), vamm.gen3_q0()])
    pose0 = wmm.ee_pose(q)
    p0, quat0 = pose0[:3, 3].copy(), quat_from_matrix(pose0[:3, :3])  # x_e0 = FK(q0)
    controller = vamm.Controller(wmm, vamm.paper_nominal_gains(), base_rows=[0, 1],
                                 ee_tracking_gain=40.0, base_tracking_gain=20.0)
    controller.reset(p0, quat0)
    w = np.pi / 10
    steps = int(round(duration / dt))
    ee_err, base_err, peak = np.zeros((steps, 2)), np.zeros((steps, 2)), np.zeros(7)
    for k in range(steps):
        t = k * dt
        p_d = p0 + [radius_ee * np.sin(w * t), -radius_ee / 2 * np.sin(2 * w * t), 0.0]
        twist = np.array([radius_ee * w * np.cos(w * t), -radius_ee * w * np.cos(2 * w * t), 0, 0, 0, 0])
        b_d = radius_base * np.array([np.cos(w * t) - 1.0, np.sin(w * t)])
        b_rate = radius_base * w * np.array([-np.sin(w * t), np.cos(w * t)])
        status = controller.step(q, np.zeros(6), p_d, quat0, twist, b_d, b_rate, dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"controller: {status}")
        report = controller.report
        ee_err[k] = report.ee_error[:2]  # p_d - p by forward kinematics of q (no wrench: p_c = p_d)
        base_err[k] = report.base_error
        v = controller.command
        peak = np.maximum(peak, np.abs(v[4:]))
        q = q + dt * wmm.coordinate_rates(q, v)
    table = np.concatenate([np.abs(ee_err).max(0), np.sqrt((ee_err**2).mean(0)),
                            np.abs(base_err).max(0), np.sqrt((base_err**2).mean(0))])
    return table[[0, 2, 1, 3, 4, 6, 5, 7]], peak, wmm.arm.velocity_limits


def main():
    header = "            x_e(x) max  rms   x_e(y) max  rms   x_b(x) max  rms   x_b(y) max  rms   (1e-3 m)"
    rows, ok = [], True
    for name, radius in [("scenario 1", 0.05), ("scenario 2", 0.10)]:
        table, peak, limits = run(radius, radius)
        rows.append((name, table, peak, limits))
    print("Table 1 rerun (kinematic, 1 kHz, 40 s)")
    print(header)
    for name, table, _, _ in rows:
        print(f"{name:11s} " + "  ".join(f"{1e3 * x:8.4f}" for x in table))
    print("paper 1       0.2830   0.0828   0.4160   0.1760   0.6240   0.3230   0.6430   0.3050")
    print("paper 2       0.6760   0.0891   0.4640   0.1770  83.1700  39.4300  14.6600   5.6500")
    for name, _, peak, limits in rows:
        print(f"{name} peak joint speeds (rad/s): {np.array2string(peak, precision=3)}"
              f"  largest fraction of limit {np.max(peak / limits):.3f}")
    (_, first, _, _), (_, second, peak2, limits2) = rows
    ok = bool(np.all(first[[0, 2, 4, 6]] < [0.283e-3, 0.416e-3, 0.624e-3, 0.643e-3]))
    ok &= bool(max(second[0], second[2]) < 0.7e-3 and second[4] > 0.01 and np.all(peak2 <= limits2 * (1 + 1e-9)))
    print("targets met" if ok else "TARGETS MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""The 1-D hand-guiding comparison of Sec. 4.3 (Fig. 11, Table 4): one spring-damper hand (8000 N/m,
60 N s/m, anchor moved 20 mm along x by a minimum-jerk profile over 2.5 s from 1.95 s, released at
5.42 s) meets the fixed, variable and energy-tank admittances. Prints the peak force and the operator's
work of each, plus the tank energy and alpha at the peak; exits non-zero unless variable < tank < fixed."""

import sys

import numpy as np

import vamm

DT = 1e-3
IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def hand_force(t, x, v):
    if t >= 5.42:
        return 0.0
    s = min(max((t - 1.95) / 2.5, 0.0), 1.0)
    anchor = 0.02 * s**3 * (10 - 15 * s + 6 * s * s)
    rate = 0.02 * 30 * s * s * (1 - s) ** 2 / 2.5 if 1.95 < t < 4.45 else 0.0
    return 8000.0 * (anchor - x) + 60.0 * (rate - v)


def run(adm):
    peak, work, extra = 0.0, 0.0, ""
    wrench = np.zeros(6)
    for k in range(int(round(10.0 / DT))):
        x, v = adm.compliant_position[0], adm.compliant_twist[0]
        wrench[0] = hand_force(k * DT, x, v)
        status = adm.step(np.zeros(3), IDENTITY, np.zeros(6), wrench, DT)
        if not status.ok:
            raise RuntimeError(str(status))
        work += wrench[0] * 0.5 * (v + adm.compliant_twist[0]) * DT
        if abs(wrench[0]) > peak:
            peak = abs(wrench[0])
            if hasattr(adm, "alpha"):
                extra = f"alpha {adm.alpha[0]:.2f}"
            if hasattr(adm, "tank_energy"):
                extra += f", tank {adm.tank_energy:.3f} J"
    return peak, work, extra


def main():
    laws = {
        "fixed": vamm.FixedAdmittance(vamm.paper_nominal_gains()),
        "energy tank": vamm.EnergyTankAdmittance(vamm.paper_tank_parameters()),
        "variable": vamm.VariableAdmittance(vamm.paper_variable_parameters()),
    }
    results = {}
    print(f"{'law':12s} {'peak force [N]':>15s} {'operator work [J]':>18s}   at the peak")
    for name, adm in laws.items():
        results[name] = run(adm)
        peak, work, extra = results[name]
        print(f"{name:12s} {peak:15.2f} {work:18.3f}   {extra}")
    f, t, v = results["fixed"], results["energy tank"], results["variable"]
    ordered = v[0] < t[0] < f[0] and v[1] < t[1] < f[1]
    return 0 if ordered else 1


if __name__ == "__main__":
    sys.exit(main())

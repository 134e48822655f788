"""Where the door's torque comes from: one door trial (scenario 1, the first trial of
``python -m vamm.experiments door --seed 1``) under the harness's default sensing, ideal sensing, and the
default with one error source removed at a time (joint-torque offsets, sensitivity errors and noise, the
robot model's mass and centre-of-mass errors). Prints phase D-E's peak torque, phase E's mean torque
about the lever axis and the vertical, the estimate's mean error about the vertical, and the
oscillation of the estimate above 2 Hz. The lever is held at its throw through E (door.lever_release
off), the paper's plan, under which the README's sensing table was measured. Exits non-zero unless every
variant opens the door and the ideal one reads the true wrench."""

import copy
import sys

from vamm.experiments import common, config, door

SEED = 1  # the experiment's default seed
COLUMNS = [("peak_ee_torque_nm", "peak torque D-E [N m]"),
           ("push_torque_lever_axis_nm", "E: torque about the lever axis [N m]"),
           ("push_torque_vertical_nm", "E: torque about the vertical [N m]"),
           ("push_estimate_error_vertical_nm", "E: estimate's error about the vertical [N m]"),
           ("oscillation_torque_pp_nm", "estimate above 2 Hz, peak to peak [N m]"),
           ("peak_ee_force_n", "peak force D-E [N]")]


def main():
    cfg = copy.deepcopy(config.CONFIG)
    cfg["door"]["lever_release"] = False
    seed = common.trial_seeds(SEED, "door", 1)[0]
    rows, ok = [], True
    for sensing in door.SENSING:
        result = door.trial({"config": cfg, "name": "scenario1", "index": 0, "law": "variable", "seed": seed,
                             "trial": 0, "sensing": sensing})
        m = result["metrics"]
        ok = ok and result["success"]
        if sensing == "ideal":
            ok = ok and abs(m["push_estimate_error_vertical_nm"]) < 1e-6
            ok = ok and abs(m["push_estimate_error_lever_axis_nm"]) < 1e-6
        rows.append("| " + " | ".join([sensing, "yes" if result["success"] else "no"]
                                       + [f"{m[key]:.2f}" for key, _ in COLUMNS]) + " |")
    print("| sensing | door opened | " + " | ".join(title for _, title in COLUMNS) + " |")
    print("|" + "---|" * (len(COLUMNS) + 2))
    print("\n".join(rows))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

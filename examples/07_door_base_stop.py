"""Where the base stops, and how well the arm observes the wrench there. For several stops of the base
(base_hinge_offset_m: how far toward the hinge side of the handle), the door plan's kinematic dry run
(door.rollout: the controller on zero wrench, no dynamics) gives the least sigma_min of the arm's
Jacobian over phases D-E, for the first trial of each scenario of ``python -m vamm.experiments door
--seed 1``. The estimator amplifies a joint-torque error by up to 1 / sigma_min.

--trials also runs each of those trials in the simulator: the dry run's optimum is not the trials'.
--ablation runs the scenario 1 trial that goes unstable with the stop at 0.175 m under every sensing
variant of door.SENSING. Exits non-zero unless every dry run completes the plan and tracks it."""

import argparse
import copy
import sys

from vamm.experiments import common, config, door

SEED = 1  # the experiment's default seed
TRIALS = 4  # per scenario, as in Table 5: the trial seeds are drawn as door.run draws them
OFFSETS_M = (0.10, 0.15, 0.175, 0.20, 0.25)


def spec(offset, scenario, trial, sensing="default"):
    cfg = copy.deepcopy(config.CONFIG)
    cfg["door"]["base_hinge_offset_m"] = offset
    seed = common.trial_seeds(SEED, "door", 3 * TRIALS)[scenario * TRIALS + trial]
    return {"config": cfg, "name": f"scenario{scenario + 1}", "index": scenario, "law": "variable",
            "seed": seed, "trial": trial, "sensing": sensing}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", action="store_true", help="also run the trials in the simulator")
    parser.add_argument("--ablation", action="store_true", help="the 0.175 m trial under every sensing variant")
    args = parser.parse_args(argv)
    ok = True
    print("| base stop toward the hinge [m] | " + " | ".join(f"scenario {s + 1}" for s in range(3)) + " |")
    print("|---|---|---|---|")
    for offset in OFFSETS_M:
        cells = []
        for scenario in range(3):
            dry = door.rollout(spec(offset, scenario, 0))
            ok = ok and dry["final_phase"] == "done" and dry["max_ee_error_m"] < 1e-4
            cell = f"{dry['min_arm_sigma_de']:.3f}"
            if args.trials:
                result = door.trial(spec(offset, scenario, 0))
                m = result["metrics"]
                cell += (f" (trial: {m['min_arm_sigma_de']:.3f}, {m['peak_ee_torque_nm']:.2f} N m, "
                         f"{'opened' if result['success'] else 'failed'})")
            cells.append(cell)
        print(f"| {offset:.3f} | " + " | ".join(cells) + " |")
    if args.ablation:
        print("\n| sensing | least sigma_min D-E | peak torque D-E [N m] | peak force D-E [N] | door opened |")
        print("|---|---|---|---|---|")
        for sensing in door.SENSING:
            result = door.trial(spec(0.175, 0, 1, sensing))
            m = result["metrics"]
            print(f"| {sensing} | {m['min_arm_sigma_de']:.3f} | {m['peak_ee_torque_nm']:.2f} | "
                  f"{m['peak_ee_force_n']:.1f} | {'yes' if result['success'] else 'no'} |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

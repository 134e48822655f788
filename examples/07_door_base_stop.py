"""Where the base stops, and how well the arm observes the wrench there. For several stops of the base
(base_hinge_offset_m: how far toward the hinge side of the handle), the door plan's kinematic dry run
(door.rollout: the controller on zero wrench, no dynamics) gives the least sigma_min of the arm's
Jacobian over phases D-E, for the first trial of each scenario of ``python -m vamm.experiments door
--seed 1``. The estimator amplifies a joint-torque error by up to 1 / sigma_min.

--trials also runs each of those trials in the simulator: without the start tare (door.tare_at_start,
off here, as these studies were measured, as is the lever release) the dry run's optimum is not the
trials'.
--ablation runs the scenario 1 trial that goes unstable with the stop at 0.175 m under every sensing
variant of door.SENSING, and --damping the two trials that go unstable (0.175 and 0.20 m) with the
variable law's force-dependent damping (eq. 15-16) changed one weight at a time, and with fixed gains.
--floor runs every variable-law trial of seeds 1-5 at the former default stop (0.10 m) and at those two
with the paper's rotational b_min and with higher ones (720 trials; --jobs workers).
Exits non-zero unless every dry run completes the plan and tracks it."""

import argparse
import copy
import sys

import numpy as np

from vamm.experiments import common, config, door

SEED = 1  # the experiment's default seed
TRIALS = 4  # per scenario, as in Table 5: the trial seeds are drawn as door.run draws them
OFFSETS_M = (0.10, 0.15, 0.175, 0.20, 0.25)
UNSTABLE = ((0.175, 0, 1), (0.20, 0, 0))  # (stop, scenario index, trial) of the trials that go unstable


# (title, law, overrides of the law's paper parameters, as door.law_parameters takes them)
DAMPING_VARIANTS = [
    ("variable law, Sec. 4.3", "variable", {}),
    ("translational beta2 = 0", "variable", {"translational": {"beta2": 0.0}}),
    ("rotational beta2 = 0", "variable", {"rotational": {"beta2": 0.0}}),
    ("rotational b_min = 2.5 N m s/rad (paper: 1)", "variable", {"rotational": {"b_min": 2.5}}),
    ("fixed gains, Table 2", "fixed", {}),
]


FLOOR_STOPS_M = (0.10, 0.175, 0.20)  # the former default stop and the two with unstable trials
FLOOR_SEEDS = (1, 2, 3, 4, 5)
ROTATIONAL_B_MIN = (1.0, 1.5, 2.0, 2.5)  # N m s/rad: from Sec. 4.3 up to 2.5, which opened both


def spec(offset, scenario, trial, sensing="default", law="variable", seed=SEED):
    cfg = copy.deepcopy(config.CONFIG)
    cfg["door"]["base_hinge_offset_m"] = offset
    # These studies were made before the robot tared its torque sensing at the start as well: they run
    # as measured then. With the start tare the two trials of UNSTABLE open the door.
    cfg["door"]["tare_at_start"] = False
    cfg["door"]["lever_release"] = False  # held at its throw through E, as then
    trial_seed = common.trial_seeds(seed, "door", 3 * TRIALS)[scenario * TRIALS + trial]
    return {"config": cfg, "name": f"scenario{scenario + 1}", "index": scenario, "law": law,
            "seed": trial_seed, "trial": trial, "sensing": sensing}


def print_table(header, rows):
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for row in rows:
        print("| " + " | ".join(row) + " |")


def dry_run_rows(with_trials):
    """One row per stop: the dry run's least sigma_min per scenario (and the trial's, with_trials);
    False as the second value if a dry run did not complete and track the plan."""
    rows, ok = [], True
    for offset in OFFSETS_M:
        cells = [f"{offset:.3f}"]
        for scenario in range(3):
            dry = door.rollout(spec(offset, scenario, 0))
            ok = ok and dry["final_phase"] == "done" and dry["max_ee_error_m"] < 1e-4
            cell = f"{dry['min_arm_sigma_de']:.3f}"
            if with_trials:
                result = door.trial(spec(offset, scenario, 0))
                m = result["metrics"]
                cell += (f" (trial: {m['min_arm_sigma_de']:.3f}, {m['peak_ee_torque_nm']:.2f} N m, "
                         f"{'opened' if result['success'] else 'failed'})")
            cells.append(cell)
        rows.append(cells)
    return rows, ok


def outcome(result):
    m = result["metrics"]
    return (f"{m['peak_ee_torque_nm']:.2f} N m, {m['peak_ee_force_n']:.1f} N, "
            f"{'opened' if result['success'] else 'failed'}")


def ablation_rows():
    rows = []
    for sensing in door.SENSING:
        result = door.trial(spec(*UNSTABLE[0], sensing))
        rows.append([sensing, f"{result['metrics']['min_arm_sigma_de']:.3f}", outcome(result)])
    return rows


def damping_rows():
    rows = []
    for title, law, overrides in DAMPING_VARIANTS:
        runs = [dict(spec(*unstable, law=law), admittance=overrides) for unstable in UNSTABLE]
        rows.append([title] + [outcome(door.trial(run)) for run in runs])
    return rows


def floor_rows(jobs):
    """Per stop and rotational b_min: the variable-law trials of FLOOR_SEEDS that failed, and the peak
    D-E torque and torque oscillation over all of them."""
    groups = [(offset, b_min) for offset in FLOOR_STOPS_M for b_min in ROTATIONAL_B_MIN]
    specs = [dict(spec(offset, scenario, trial, seed=seed),
                  admittance={"rotational": {"b_min": b_min}}, group=(offset, b_min))
             for offset, b_min in groups for seed in FLOOR_SEEDS
             for scenario in range(3) for trial in range(TRIALS)]
    results = common.run_trials(door.trial, specs, jobs=jobs, label="door")
    rows = []
    for group in groups:
        mine = [r for s, r in zip(specs, results) if s["group"] == group]
        torque = [r["metrics"]["peak_ee_torque_nm"] for r in mine]
        oscillation = [r["metrics"]["oscillation_torque_pp_nm"] for r in mine]
        failed = sum(not r["success"] for r in mine)
        rows.append([f"{group[0]:.3f}", f"{group[1]:g}", f"{failed} / {len(mine)}",
                     f"{np.median(torque):.2f}", f"{max(torque):.2f}", f"{np.median(oscillation):.2f}"])
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", action="store_true", help="also run the trials in the simulator")
    parser.add_argument("--ablation", action="store_true", help="one unstable trial, each sensing variant")
    parser.add_argument("--damping", action="store_true", help="the unstable trials, the damping changed")
    parser.add_argument("--floor", action="store_true", help="seeds 1-5, 3 stops, 4 rotational b_min")
    parser.add_argument("--jobs", type=int, default=None, help="worker processes for --floor")
    args = parser.parse_args(argv)
    rows, ok = dry_run_rows(args.trials)
    print_table(["base stop toward the hinge [m]"] + [f"scenario {s + 1}" for s in range(3)], rows)
    if args.ablation:
        print()
        print_table(["sensing", "least sigma_min D-E", "peak torque and force D-E, door"], ablation_rows())
    if args.damping:
        print()
        columns = [f"stop {o:.3f} m, scenario {s + 1} trial {t}" for o, s, t in UNSTABLE]
        print_table(["admittance"] + columns, damping_rows())
    if args.floor:
        print()
        print_table(["stop [m]", "rotational b_min [N m s/rad]", "failed", "median peak torque D-E [N m]",
                     "largest [N m]", "median torque oscillation [N m]"], floor_rows(args.jobs))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

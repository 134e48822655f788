"""Where the base stops, and how well the arm observes the wrench there. For several stops of the base
(base_hinge_offset_m: how far toward the hinge side of the handle), the door plan's kinematic dry run
(door.rollout: the controller on zero wrench, no dynamics) gives the least sigma_min of the arm's
Jacobian over phases D-E, for the first trial of each scenario of ``python -m vamm.experiments door
--seed 1``. The estimator amplifies a joint-torque error by up to 1 / sigma_min.

--trials also runs each of those trials in the simulator: the dry run's optimum is not the trials'.
--ablation runs the scenario 1 trial that goes unstable with the stop at 0.175 m under every sensing
variant of door.SENSING, and --damping the two trials that go unstable (0.175 and 0.20 m) with the
variable law's force-dependent damping (eq. 15-16) changed one weight at a time, and with fixed gains.
Exits non-zero unless every dry run completes the plan and tracks it."""

import argparse
import copy
import sys

import vamm
from vamm.experiments import common, config, door

SEED = 1  # the experiment's default seed
TRIALS = 4  # per scenario, as in Table 5: the trial seeds are drawn as door.run draws them
OFFSETS_M = (0.10, 0.15, 0.175, 0.20, 0.25)
UNSTABLE = ((0.175, 0, 1), (0.20, 0, 0))  # (stop, scenario index, trial) of the trials that go unstable


def variable_law(part=None, weight=None, value=None):
    """Sec. 4.3's variable-law parameters, with one weight of one part (translational or rotational)
    replaced."""
    parameters = vamm.paper_variable_parameters()
    if part is not None:
        shaping = getattr(parameters, part)
        setattr(shaping, weight, value)
        setattr(parameters, part, shaping)
    return parameters


DAMPING_VARIANTS = [
    ("variable law, Sec. 4.3", "variable", variable_law()),
    ("translational beta2 = 0", "variable", variable_law("translational", "beta2", 0.0)),
    ("rotational beta2 = 0", "variable", variable_law("rotational", "beta2", 0.0)),
    ("rotational b_min = 2.5 N m s/rad (paper: 1)", "variable", variable_law("rotational", "b_min", 2.5)),
    ("fixed gains, Table 2", "fixed", vamm.paper_nominal_gains()),
]


def spec(offset, scenario, trial, sensing="default", law="variable"):
    cfg = copy.deepcopy(config.CONFIG)
    cfg["door"]["base_hinge_offset_m"] = offset
    seed = common.trial_seeds(SEED, "door", 3 * TRIALS)[scenario * TRIALS + trial]
    return {"config": cfg, "name": f"scenario{scenario + 1}", "index": scenario, "law": law,
            "seed": seed, "trial": trial, "sensing": sensing}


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
    for title, law, parameters in DAMPING_VARIANTS:
        runs = [dict(spec(*unstable, law=law), admittance=parameters) for unstable in UNSTABLE]
        rows.append([title] + [outcome(door.trial(run)) for run in runs])
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", action="store_true", help="also run the trials in the simulator")
    parser.add_argument("--ablation", action="store_true", help="one unstable trial, each sensing variant")
    parser.add_argument("--damping", action="store_true", help="the unstable trials, the damping changed")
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
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""Sec. 4.2 in the simulator: dual-trajectory tracking of the EE and the mobile base by eq. 6 over two
cycles (40 s), base rows x and y, scenario 1 (both feasible) and scenario 2 (the base must yield).
Errors are the simulator's ground truth (tool point and base pose), not the controller's model."""

import numpy as np

from . import common

PAPER = {  # Table 1, 1e-3 m: max and RMS of x_e(x), x_e(y), x_b(x), x_b(y)
    "scenario1": {"ee_max_mm": [0.283, 0.416], "ee_rms_mm": [0.0828, 0.176],
                  "mb_max_mm": [0.624, 0.643], "mb_rms_mm": [0.323, 0.305]},
    "scenario2": {"ee_max_mm": [0.676, 0.464], "ee_rms_mm": [0.0891, 0.177],
                  "mb_max_mm": [83.17, 14.66], "mb_rms_mm": [39.43, 5.65]},
}
SCENARIOS = ["scenario1", "scenario2"]
PER_TRIAL_METRICS = ["ee_max_mm", "mb_max_mm", "largest_fraction_of_limit", "elbow_min_rad"]
# A trial whose joint 4 went below this came out of the stretch bent the other way (-0.98 rad when it
# does; a trial that comes back dips no lower than about +0.002).
FLIPPED_BELOW_RAD = -0.1


def joint_range(tc):
    """The third level's preferred joint ranges (vamm.JointRangeKeeping) from the tracking section, None
    entries free; None (eq. 6's two levels) at gain 0."""
    import vamm

    if not tc["joint_range_gain"]:
        return None
    lower = [-np.inf if b is None else b for b in tc["joint_range_lower_rad"]]
    upper = [np.inf if b is None else b for b in tc["joint_range_upper_rad"]]
    return vamm.JointRangeKeeping(np.asarray(lower, float), np.asarray(upper, float), tc["joint_range_gain"])


def limit_handling(tc):
    """vamm.LimitHandling named by the tracking section's limit_handling."""
    import vamm

    names = {"scale": vamm.LimitHandling.SCALE,
             "saturate_in_null_space": vamm.LimitHandling.SATURATE_IN_NULL_SPACE}
    if tc["limit_handling"] not in names:
        raise ValueError(f"[tracking] limit_handling = {tc['limit_handling']!r}: must be one of {sorted(names)}")
    return names[tc["limit_handling"]]


def trial(spec):
    import vamm
    import vamm.sim

    cfg, scenario = spec["config"], spec["scenario"]
    tc = cfg["tracking"]
    radius_ee, radius_base = tc[scenario]["radius_ee_m"], tc[scenario]["radius_base_m"]
    duration = spec.get("duration_s", tc["duration_s"])
    sim, wmm, p0, quat0, b0 = common.start_at_paper_q0(cfg, spec["seed"])
    controller = vamm.Controller(wmm, vamm.paper_nominal_gains(), base_rows=tc["base_rows"],
                                 ee_tracking_gain=tc["ee_tracking_gain"],
                                 base_tracking_gain=tc["base_tracking_gain"], joint_range=joint_range(tc),
                                 joint_limits=common.joint_limits(cfg), limit_handling=limit_handling(tc))
    controller.reset(p0, quat0)
    dt = sim.control_period
    w = np.pi / 10.0
    steps = int(round(duration / dt))
    log = {k: np.zeros((steps, n)) for k, n in
           [("t", 1), ("ee_ref", 3), ("ee", 3), ("base_ref", 2), ("base", 3), ("v", 11), ("qd_arm", 7), ("q", 10)]}
    zero = np.zeros(6)
    for k in range(steps):
        t = k * dt
        p_d = p0 + [radius_ee * np.sin(w * t), -radius_ee / 2.0 * np.sin(2.0 * w * t), 0.0]
        twist = np.array([radius_ee * w * np.cos(w * t), -radius_ee * w * np.cos(2.0 * w * t), 0, 0, 0, 0])
        b_d = b0 + radius_base * np.array([np.cos(w * t) - 1.0, np.sin(w * t)])
        b_rate = radius_base * w * np.array([-np.sin(w * t), np.cos(w * t)])
        m = sim.measurement
        status = controller.step(m.q, zero, p_d, quat0, twist, b_d, b_rate, dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"tracking {scenario}: controller {status} at t = {t:.3f} s")
        v = controller.command
        position, _ = sim.tool_pose
        log["t"][k] = t
        log["ee_ref"][k], log["ee"][k] = p_d, position
        log["base_ref"][k], log["base"][k] = b_d, sim.base_pose
        log["v"][k] = v
        log["qd_arm"][k] = sim.arm_velocities
        log["q"][k] = sim.q
        sim.command(v)
        sim.step()
    ee_err = (log["ee_ref"] - log["ee"])[:, :2] * 1e3
    mb_err = (log["base_ref"] - log["base"][:, :2]) * 1e3
    limits = np.asarray(wmm.arm.velocity_limits)
    peak_arm = np.abs(log["qd_arm"]).max(axis=0)
    peak_command = np.abs(log["v"][:, 4:]).max(axis=0)
    metrics = {
        "ee_max_mm": np.abs(ee_err).max(axis=0).tolist(),
        "ee_rms_mm": np.sqrt((ee_err**2).mean(axis=0)).tolist(),
        "mb_max_mm": np.abs(mb_err).max(axis=0).tolist(),
        "mb_rms_mm": np.sqrt((mb_err**2).mean(axis=0)).tolist(),
        "peak_joint_speed_rad_s": peak_arm.tolist(),
        "peak_joint_command_rad_s": peak_command.tolist(),
        "joint_speed_limit_rad_s": limits.tolist(),
        "largest_fraction_of_limit": float(np.max(peak_arm / limits)),
        "command_within_limits": bool(np.all(peak_command <= limits * (1.0 + 1e-9))),
        # Joint 4's least angle: below FLIPPED_BELOW_RAD the elbow has flipped through its stretch.
        "elbow_min_rad": float(log["q"][:, 6].min()),
        "stop_distance_min_rad": common.stop_distance_min(log["q"][:, 3:], wmm.arm),
    }
    return {"scenario": scenario, "metrics": metrics, "log": log}


def run(cfg, out, trials, seed, executor=None, jobs=None, duration_s=None, progress=True):
    specs = []
    seeds = common.trial_seeds(seed, "tracking", len(SCENARIOS) * trials)
    for i, scenario in enumerate(SCENARIOS):
        for j in range(trials):
            spec = {"config": cfg, "scenario": scenario, "seed": seeds[i * trials + j], "trial": j}
            if duration_s is not None:
                spec["duration_s"] = duration_s
            specs.append(spec)
    results = common.run_trials(trial, specs, executor, jobs, progress, "tracking")
    summary = {"trials": trials}
    for scenario in SCENARIOS:
        mine = [r for r in results if r["scenario"] == scenario]
        for j, r in enumerate(mine):
            common.save_log(out / "logs" / "tracking", f"{scenario}_trial{j}", r["log"])
        metrics = {}
        for key in mine[0]["metrics"]:
            values = [r["metrics"][key] for r in mine]
            if isinstance(values[0], bool):
                metrics[key] = all(values)
            elif isinstance(values[0], list):
                metrics[key] = np.max(np.asarray(values), axis=0).tolist() if "peak" in key or "max" in key \
                    else np.mean(np.asarray(values), axis=0).tolist()
            elif key.endswith("_min_rad"):
                metrics[key] = float(np.min(values))
            else:
                metrics[key] = float(np.max(values))
        metrics["per_trial"] = [{k: r["metrics"][k] for k in PER_TRIAL_METRICS} for r in mine]
        summary[scenario] = metrics
    summary["paper"] = PAPER
    common.write_json(out / "tracking.json", summary)
    figures(results, out)
    return summary


def figures(results, out):
    plt = common.figure_module()
    first = {r["scenario"]: r["log"] for r in reversed(results)}
    for number, scenario in [(3, "scenario1"), (4, "scenario2")]:
        log = first[scenario]
        fig, axes = plt.subplots(1, 2, figsize=(10, 4.4))
        for ax, ref, actual, who in ((axes[0], log["ee_ref"], log["ee"], "EE"),
                                     (axes[1], log["base_ref"], log["base"], "MB")):
            ax.plot(ref[:, 0], ref[:, 1], "k--", label=f"{who} reference")
            ax.plot(actual[:, 0], actual[:, 1], label=f"{who} (simulated)")
            ax.plot(actual[0, 0], actual[0, 1], "o", color="tab:green", ms=5, label="start")
            ax.set(xlabel="x [m]", ylabel="y [m]")
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        axes[0].set_title(f"End effector, {scenario}")
        axes[1].set_title(f"Mobile base, {scenario}")
        fig.tight_layout()
        fig.savefig(out / f"fig{number}_tracking_{scenario}.png", dpi=110)
        plt.close(fig)
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for col, scenario in enumerate(SCENARIOS):
        log = first[scenario]
        t = log["t"][:, 0]
        ee = (log["ee_ref"] - log["ee"])[:, :2] * 1e3
        mb = (log["base_ref"] - log["base"][:, :2]) * 1e3
        for i, axis in enumerate("xy"):
            axes[0, col].plot(t, ee[:, i], label=f"{axis} (RMS {np.sqrt((ee[:, i] ** 2).mean()):.3f} mm)")
            axes[1, col].plot(t, mb[:, i], label=f"{axis} (RMS {np.sqrt((mb[:, i] ** 2).mean()):.3f} mm)")
        axes[0, col].set(ylabel="EE error [mm]", title=scenario)
        axes[1, col].set(xlabel="time [s]", ylabel="MB error [mm]")
        for ax in axes[:, col]:
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
    fig.suptitle("Tracking errors, reference - simulated (ground truth)")
    fig.tight_layout()
    fig.savefig(out / "fig5_tracking_errors.png", dpi=110)
    plt.close(fig)


def table(summary):
    lines = ["| scenario | | EE x max | EE x RMS | EE y max | EE y RMS | MB x max | MB x RMS | MB y max | MB y RMS |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for scenario in SCENARIOS:
        for who, data in [("ours", summary[scenario]), ("paper", PAPER[scenario])]:
            cells = []
            for axis in range(2):
                for key in ("ee_max_mm", "ee_rms_mm"):
                    cells.append(data[key][axis])
            for axis in range(2):
                for key in ("mb_max_mm", "mb_rms_mm"):
                    cells.append(data[key][axis])
            lines.append(f"| {scenario} | {who} | " + " | ".join(f"{c:.3f}" for c in cells) + " |")
    for scenario in SCENARIOS:
        peak = summary[scenario]["peak_joint_speed_rad_s"]
        lines.append(f"\n{scenario}: peak arm joint speeds (rad/s) " + ", ".join(f"{p:.3f}" for p in peak)
                     + f"; largest fraction of the limit {summary[scenario]['largest_fraction_of_limit']:.3f}"
                     + f"; joint 4 at least {summary[scenario]['elbow_min_rad']:.3f} rad")
        per_trial = summary[scenario]["per_trial"]
        if len(per_trial) > 1:
            ee = np.array([t["ee_max_mm"] for t in per_trial])
            lines.append(f"{scenario}, {len(per_trial)} trials: largest EE error per trial "
                         f"x {ee[:, 0].min():.3f}-{ee[:, 0].max():.3f}, "
                         f"y {ee[:, 1].min():.3f}-{ee[:, 1].max():.3f} mm; "
                         f"elbow flipped (joint 4 below {FLIPPED_BELOW_RAD} rad) in "
                         f"{sum(t['elbow_min_rad'] < FLIPPED_BELOW_RAD for t in per_trial)}")
    return "Table 1 (errors in mm, simulator ground truth)\n\n" + "\n".join(lines)

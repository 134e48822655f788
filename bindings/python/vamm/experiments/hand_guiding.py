"""Sec. 4.3 hand guiding in the simulator (Figs. 9-11, Table 4): the WMM holds its initial pose while a
simulated hand pushes the tool about 20 mm along x (the harness's operator) and, in a rotational
variant, twists it about 10 deg (a rotational spring-damper hand applied at the tool point). The
controller reads the joint-torque wrench estimate, tared in joint space at rest before the hand takes the
tool (config "tare_window_s"); forces, displacements and work are the simulator's ground truth. The
three gain laws meet the same hand in each trial."""

import numpy as np

from . import common

LAWS = ["fixed", "energy_tank", "variable"]
VARIANTS = ["translational", "rotational"]
PAPER = {  # Table 4: mean and standard deviation over 10 trials
    "fixed": {"peak_force_n": [35.34, 4.82], "rms_force_n": [14.82, 2.21],
              "ee_compliance_mm": [20.43, 3.21], "energy_j": [0.92, 0.11]},
    "energy_tank": {"peak_force_n": [15.36, 2.41], "rms_force_n": [6.75, 0.89],
                    "ee_compliance_mm": [21.24, 2.77], "energy_j": [0.44, 0.07]},
    "variable": {"peak_force_n": [11.87, 1.81], "rms_force_n": [5.43, 0.52],
                 "ee_compliance_mm": [21.70, 2.48], "energy_j": [0.36, 0.05]},
}
METRICS = ["peak_force_n", "rms_force_n", "ee_compliance_mm", "energy_j"]
ROTATIONAL_METRICS = ["peak_torque_nm", "rms_torque_nm", "ee_compliance_deg", "energy_j"]


def sample_hand(cfg, rng):
    """One trial's hand: each parameter scaled by U[1 - f, 1 + f], the timing shifted by +- t."""
    hc = cfg["hand_guiding"]
    f = hc["variation"]

    def scale():
        return rng.uniform(1.0 - f, 1.0 + f)

    shift = rng.uniform(-hc["timing_variation_s"], hc["timing_variation_s"])
    return {
        "stiffness": hc["stiffness_n_m"] * scale(), "damping": hc["damping_n_s_m"] * scale(),
        "displacement": hc["displacement_m"] * scale(), "duration": hc["move_duration_s"] * scale(),
        "start": hc["start_s"] + shift, "release": hc["release_s"] + shift,
        "angle": np.radians(hc["rotation_angle_deg"]) * scale(),
        "rotational_stiffness": hc["rotational_stiffness_n_m_rad"] * scale(),
        "rotational_damping": hc["rotational_damping_n_m_s_rad"] * scale(),
    }


def admittance_parameters(law):
    import vamm

    return {"fixed": vamm.paper_nominal_gains, "energy_tank": vamm.paper_tank_parameters,
            "variable": vamm.paper_variable_parameters}[law]()


def trial(spec):
    import vamm
    import vamm.sim

    cfg, law, variant, hand = spec["config"], spec["law"], spec["variant"], spec["hand"]
    hc = cfg["hand_guiding"]
    duration = spec.get("duration_s", hc["duration_s"])
    sim, wmm, p0, quat0, b0 = common.start_at_paper_q0(cfg, spec["seed"])
    controller = vamm.Controller(wmm, admittance_parameters(law), base_rows=[0, 1],
                                 ee_tracking_gain=cfg["tracking"]["ee_tracking_gain"],
                                 base_tracking_gain=cfg["tracking"]["base_tracking_gain"],
                                 joint_limits=common.joint_limits(cfg))
    controller.reset(p0, quat0)
    tool_p0, tool_q0 = (np.asarray(a).copy() for a in sim.tool_pose)
    if variant == "translational":
        op = vamm.sim.OperatorParameters()
        op.stiffness, op.damping = hand["stiffness"], hand["damping"]
        op.displacement = np.array([hand["displacement"], 0.0, 0.0])
        op.start_time, op.duration, op.release_time = hand["start"], hand["duration"], hand["release"]
        sim.attach_operator(op)
    axis = np.asarray(hc["rotation_axis"], dtype=float)
    dt = sim.control_period
    steps = int(round(duration / dt))
    log = {k: np.zeros((steps, n)) for k, n in
           [("t", 1), ("applied", 6), ("estimated", 6), ("position", 3), ("velocity", 6),
            ("rotation", 3), ("stiffness", 6), ("damping", 6), ("mass", 6), ("q", 10)]}
    zero_twist = np.zeros(6)
    tare = common.JointTorqueTare(hc["tare_window_s"])
    for k in range(steps):
        t = sim.time
        position, orientation = sim.tool_pose
        twist = sim.tool_twist
        if variant == "rotational":
            wrench = np.zeros(6)
            if t < hand["release"]:
                s, rate = common.minimum_jerk(t, hand["start"], hand["duration"])
                anchor = common.quat_mul(common.quat_from_axis_angle(axis, s * hand["angle"]), tool_q0)
                error = common.rotation_vector(common.quat_mul(anchor, common.conjugate(orientation)))
                wrench[3:] = (hand["rotational_stiffness"] * error
                              + hand["rotational_damping"] * (rate * hand["angle"] * axis - twist[3:]))
            sim.apply_tool_wrench(wrench)
        m = sim.measurement
        # Until the estimate carries the tare the robot holds still on zero wrench, as before any contact.
        estimate = np.asarray(m.estimated_wrench) if tare.done else np.zeros(6)
        tare.update(sim, m, t)
        status = controller.step(m.q, estimate, p0, quat0, zero_twist, b0, np.zeros(2), dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"hand guiding {law}/{variant}: controller {status} at t = {t:.3f} s")
        gains = controller.report.admittance_gains
        log["t"][k] = t
        log["applied"][k] = m.applied_wrench
        log["estimated"][k] = estimate
        log["position"][k] = np.asarray(position) - tool_p0
        log["velocity"][k] = twist
        log["q"][k] = sim.q
        log["rotation"][k] = common.rotation_vector(common.quat_mul(orientation, common.conjugate(tool_q0)))
        for name, part in (("stiffness", "stiffness"), ("damping", "damping"), ("mass", "mass")):
            log[name][k] = np.concatenate([np.ravel(getattr(gains.translational, part)),
                                           np.ravel(getattr(gains.rotational, part))])
        sim.command(controller.command)
        sim.step()
    trial_metrics = metrics(log, hand, variant)
    trial_metrics["stop_distance_min_rad"] = common.stop_distance_min(log["q"][:, 3:], wmm.arm)
    return {"law": law, "variant": variant, "trial": spec["trial"], "metrics": trial_metrics, "log": log}


def metrics(log, hand, variant):
    t = log["t"][:, 0]
    contact = (t >= hand["start"]) & (t < hand["release"])
    dt = float(np.median(np.diff(t)))
    if variant == "translational":
        force = np.linalg.norm(log["applied"][contact, :3], axis=1)
        power = np.einsum("ij,ij->i", log["applied"][contact, :3], log["velocity"][contact, :3])
        return {"peak_force_n": float(force.max()), "rms_force_n": float(np.sqrt((force**2).mean())),
                "ee_compliance_mm": float(1e3 * np.linalg.norm(log["position"][contact], axis=1).max()),
                "energy_j": float(power.sum() * dt)}
    torque = np.linalg.norm(log["applied"][contact, 3:], axis=1)
    power = np.einsum("ij,ij->i", log["applied"][contact, 3:], log["velocity"][contact, 3:])
    return {"peak_torque_nm": float(torque.max()), "rms_torque_nm": float(np.sqrt((torque**2).mean())),
            "ee_compliance_deg": float(np.degrees(np.linalg.norm(log["rotation"][contact], axis=1).max())),
            "energy_j": float(power.sum() * dt)}


def run(cfg, out, trials, seed, executor=None, jobs=None, duration_s=None, progress=True):
    rng_seeds = common.trial_seeds(seed, "hand-guiding", trials)
    specs = []
    for j, trial_seed in enumerate(rng_seeds):
        hand = sample_hand(cfg, np.random.default_rng(trial_seed))
        for variant in VARIANTS:
            for law in LAWS:
                spec = {"config": cfg, "law": law, "variant": variant, "hand": hand, "seed": trial_seed,
                        "trial": j}
                if duration_s is not None:
                    spec["duration_s"] = duration_s
                specs.append(spec)
    results = common.run_trials(trial, specs, executor, jobs, progress, "hand-guiding")
    for r in results:
        common.save_log(out / "logs" / "hand_guiding", f"{r['variant']}_{r['law']}_trial{r['trial']}", r["log"])
    summary = {"trials": trials}
    per_law = {}
    for variant, keys in (("translational", METRICS), ("rotational", ROTATIONAL_METRICS)):
        block = {}
        for law in LAWS:
            mine = [r["metrics"] for r in results if r["law"] == law and r["variant"] == variant]
            block[law] = {key: common.mean_std([m[key] for m in mine]) for key in keys}
            block[law]["stop_distance_min_rad"] = min(m["stop_distance_min_rad"] for m in mine)
            per_law[(variant, law)] = mine
        block["welch_p"] = welch(per_law, variant, keys)
        if variant == "translational":
            summary.update(block)
        else:
            summary["rotational"] = block
    summary["paper"] = PAPER
    common.write_json(out / "hand_guiding.json", summary)
    figures(results, out)
    return summary


def welch(per_law, variant, keys):
    """Welch's t-test p-values of the variable law against each other law, per metric."""
    from scipy import stats

    result = {}
    for other in ("fixed", "energy_tank"):
        result[f"variable_vs_{other}"] = {}
        for key in keys:
            a = [m[key] for m in per_law[(variant, "variable")]]
            b = [m[key] for m in per_law[(variant, other)]]
            p = stats.ttest_ind(a, b, equal_var=False).pvalue if len(a) > 1 else float("nan")
            result[f"variable_vs_{other}"][key] = float(p)
    return result


LAW_STYLES = {"fixed": dict(color="tab:red", ls="--", label="fixed"),
              "energy_tank": dict(color="tab:orange", ls="-.", label="energy tank"),
              "variable": dict(color="tab:blue", ls="-", label="variable")}


def shade_contact(ax, log):
    """The interval the simulated hand is attached to the tool (its spring pulls lightly before it
    moves and lets go at the release)."""
    t = log["t"][:, 0]
    on = np.flatnonzero(np.linalg.norm(log["applied"], axis=1) > 1e-9)
    if on.size:
        ax.axvspan(t[on[0]], t[on[-1]], color="0.92", zorder=0, lw=0, label="hand attached")


def figures(results, out):
    plt = common.figure_module()
    first = {(r["variant"], r["law"]): r["log"] for r in results if r["trial"] == 0}

    # Fig. 9: the operator's force, its estimate and the EE displacement, the three gain laws overlaid.
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for law in LAWS:
        log = first[("translational", law)]
        t = log["t"][:, 0]
        axes[0].plot(t, log["applied"][:, 0], **LAW_STYLES[law])
        axes[0].plot(t, log["estimated"][:, 0], color=LAW_STYLES[law]["color"], alpha=0.35, lw=0.8)
        axes[1].plot(t, 1e3 * log["position"][:, 0], **LAW_STYLES[law])
    shade_contact(axes[0], first[("translational", "variable")])
    shade_contact(axes[1], first[("translational", "variable")])
    axes[0].plot([], [], color="0.4", alpha=0.35, lw=0.8, label="estimated (faint)")
    axes[0].set(ylabel="operator force x [N]", title="1-D hand guiding: the same hand, three gain laws")
    axes[1].set(xlabel="time [s]", ylabel="EE displacement x [mm]")
    for ax in axes:
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "fig9_hand_guiding_force_position.png", dpi=110)
    plt.close(fig)

    # Fig. 10: the admittance parameters along x under each law (eq. 13-17).
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for law in LAWS:
        log = first[("translational", law)]
        t = log["t"][:, 0]
        axes[0].plot(t, 1.0 - log["stiffness"][:, 0] / log["stiffness"][0, 0], **LAW_STYLES[law])
        for ax, name in zip(axes[1:], ("stiffness", "damping", "mass")):
            ax.plot(t, log[name][:, 0], **LAW_STYLES[law])
    axes[0].set(ylabel=r"$\alpha = 1 - K/K_0$ [-]")
    for ax, name, unit in zip(axes[1:], ("stiffness", "damping", "mass"), ("N/m", "N s/m", "kg")):
        ax.set(ylabel=f"{name} x [{unit}]")
    axes[-1].set_xlabel("time [s]")
    for ax in axes:
        shade_contact(ax, first[("translational", "variable")])
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper right")
    fig.suptitle("Admittance parameters along x under the three gain laws")
    fig.tight_layout()
    fig.savefig(out / "fig10_hand_guiding_parameters.png", dpi=110)
    plt.close(fig)

    # Fig. 11: force and displacement of the three laws, translational push and rotational twist.
    for variant, number in (("translational", "fig11"), ("rotational", "fig11r")):
        fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
        for law in LAWS:
            log = first[(variant, law)]
            t = log["t"][:, 0]
            if variant == "translational":
                axes[0].plot(t, log["applied"][:, 0], **LAW_STYLES[law])
                axes[1].plot(t, 1e3 * log["position"][:, 0], **LAW_STYLES[law])
            else:
                axes[0].plot(t, log["applied"][:, 5], **LAW_STYLES[law])
                axes[1].plot(t, np.degrees(log["rotation"][:, 2]), **LAW_STYLES[law])
        if variant == "translational":
            axes[0].set(ylabel="operator force x [N]", title="Fixed, energy-tank and variable admittance")
            axes[1].set(xlabel="time [s]", ylabel="EE displacement x [mm]")
        else:
            axes[0].set(ylabel="operator torque z [N m]", title="Rotational hand guiding (twist about z)")
            axes[1].set(xlabel="time [s]", ylabel="EE rotation about z [deg]")
        for ax in axes:
            shade_contact(ax, first[(variant, "variable")])
            ax.legend(fontsize=8, loc="upper right")
            ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(out / f"{number}_hand_guiding_{variant}.png", dpi=110)
        plt.close(fig)


def table(summary):
    lines = ["| metric | fixed (ours) | fixed (paper) | energy tank (ours) | energy tank (paper) | variable (ours) | variable (paper) | p var/fixed | p var/tank |",
             "|---|---|---|---|---|---|---|---|---|"]
    p = summary["welch_p"]
    for key in METRICS:
        cells = []
        for law in LAWS:
            cells += [common.fmt(summary[law][key]), common.fmt(PAPER[law][key])]
        cells += [f"{p['variable_vs_fixed'][key]:.2g}", f"{p['variable_vs_energy_tank'][key]:.2g}"]
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    rot = summary["rotational"]
    lines += ["", "Rotational variant (twist about z)", "",
              "| metric | fixed | energy tank | variable | p var/fixed | p var/tank |", "|---|---|---|---|---|---|"]
    for key in ROTATIONAL_METRICS:
        cells = [common.fmt(rot[law][key], 3) for law in LAWS]
        cells += [f"{rot['welch_p']['variable_vs_fixed'][key]:.2g}",
                  f"{rot['welch_p']['variable_vs_energy_tank'][key]:.2g}"]
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    return f"Table 4 ({summary['trials']} trials, mean ± std)\n\n" + "\n".join(lines)

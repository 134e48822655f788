"""Table 3 and Figs. 7-8 in the simulator: the wrench estimated from the joint torques against the
wrist force/torque sensor while an operator pushes and twists the tool and the admittance (Table 2,
zero desired wrench and a fixed reference) lets it yield. The harness's default sensor model applies:
joint-torque offsets, sensitivity errors, noise and a one-cycle delay, and the robot's own model off by
5 % in mass and 5 mm in centre of mass. The estimate is tared in joint space at rest before the hand takes
the tool (config "tare_window_s"): the mean residual tau_model - tau_sensor over the window becomes the
estimator's torque offset. Beside the estimator's error, the error that the injected torque-sensor errors
alone map to at the tool, (J^T)^+ (tau_sensor - tau_true), tared the same way, shows what the estimator
adds to them; the untared estimate's errors are reported too."""

import numpy as np

from . import common

PAPER = {"force_max_error_n": [5.33, 5.16, 2.41], "force_rms_error_n": [1.57, 1.79, 0.92],
         "torque_max_error_nm": [0.088, 0.089, 0.11], "torque_rms_error_nm": [0.025, 0.029, 0.028]}


def excitation(cfg, rng):
    """Six pushes, one per wrench axis (x, y, z forces, then torques), each out and back by a
    minimum-jerk profile, random sign, stroke and grip scaled by U[1 - f, 1 + f]."""
    ec = cfg["estimation"]
    f = ec["variation"]
    pushes = []
    start = 1.0
    for axis in range(6):
        stroke = (ec["push_m"] if axis < 3 else np.radians(ec["twist_deg"])) * rng.uniform(1 - f, 1 + f)
        pushes.append({"axis": axis, "amount": float(rng.choice([-1.0, 1.0]) * stroke), "start": start,
                       "duration": ec["push_duration_s"] * rng.uniform(1 - f, 1 + f)})
        start += 2.0 * pushes[-1]["duration"] + 0.8
    grip = {"k": ec["stiffness_n_m"] * rng.uniform(1 - f, 1 + f), "d": ec["damping_n_s_m"],
            "kr": ec["rotational_stiffness_n_m_rad"] * rng.uniform(1 - f, 1 + f),
            "dr": ec["rotational_damping_n_m_s_rad"]}
    return pushes, grip


def anchor_offset(pushes, t):
    """The anchor's displacement [dp; rotation vector] from the grab pose and its rate at time t."""
    offset, rate = np.zeros(6), np.zeros(6)
    for p in pushes:
        out, out_rate = common.minimum_jerk(t, p["start"], p["duration"])
        back, back_rate = common.minimum_jerk(t, p["start"] + p["duration"], p["duration"])
        offset[p["axis"]] += p["amount"] * (out - back)
        rate[p["axis"]] += p["amount"] * (out_rate - back_rate)
    return offset, rate


def trial(spec):
    import vamm
    import vamm.sim

    cfg = spec["config"]
    ec = cfg["estimation"]
    duration = spec.get("duration_s", ec["duration_s"])
    pushes, grip = excitation(cfg, np.random.default_rng(spec["seed"]))
    sim, wmm, p0, quat0, b0 = common.start_at_paper_q0(cfg, spec["seed"])
    controller = vamm.Controller(wmm, vamm.paper_nominal_gains(), base_rows=[0, 1],
                                 ee_tracking_gain=cfg["tracking"]["ee_tracking_gain"],
                                 base_tracking_gain=cfg["tracking"]["base_tracking_gain"],
                                 joint_limits=common.joint_limits(cfg))
    controller.reset(p0, quat0)
    dt = sim.control_period
    steps = int(round(duration / dt))
    log = {k: np.zeros((steps, n)) for k, n in
           [("t", 1), ("sensor", 6), ("true", 6), ("estimated", 6), ("estimated_untared", 6),
            ("estimated_raw", 6), ("tau_error", 7), ("jacobian", 42)]}
    zero_twist = np.zeros(6)
    tare = common.JointTorqueTare(ec["tare_window_s"])
    grab_p = grab_q = None
    for k in range(steps):
        t = sim.time
        position, orientation = sim.tool_pose
        twist = sim.tool_twist
        m = sim.measurement
        tared_before = tare.done
        if tare.update(sim, m, t) and not tared_before:
            # The tare is complete; the hand takes the tool where it is now.
            grab_p, grab_q = np.asarray(position).copy(), np.asarray(orientation).copy()
        wrench = np.zeros(6)
        if tare.done:
            offset, rate = anchor_offset(pushes, t)
            anchor_q = common.quat_mul(common.quat_from_axis_angle([1, 0, 0], 0.0) if not offset[3:].any()
                                       else common.quat_from_axis_angle(offset[3:], np.linalg.norm(offset[3:])),
                                       grab_q)
            wrench[:3] = grip["k"] * (grab_p + offset[:3] - position) + grip["d"] * (rate[:3] - twist[:3])
            wrench[3:] = (grip["kr"] * common.rotation_vector(common.quat_mul(anchor_q, common.conjugate(orientation)))
                          + grip["dr"] * (rate[3:] - twist[3:]))
        sim.apply_tool_wrench(wrench)
        # Until the estimate carries the tare the robot holds still on zero wrench, as before any contact.
        estimate = np.asarray(m.estimated_wrench) if tared_before else np.zeros(6)
        status = controller.step(m.q, estimate, p0, quat0, zero_twist, b0, np.zeros(2), dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"estimation: controller {status} at t = {t:.3f} s")
        log["t"][k] = m.time
        log["sensor"][k], log["true"][k] = m.sensor_wrench, m.true_wrench
        # What the estimate would read without the tare: the offset mapped back at this pose.
        untared = np.asarray(m.estimated_wrench)
        if tared_before:
            jacobian = np.asarray(m.jacobian)
            untared = untared + np.linalg.solve(jacobian @ jacobian.T, jacobian @ tare.offset)
        log["estimated"][k], log["estimated_untared"][k] = estimate, untared
        log["estimated_raw"][k] = m.estimated_raw
        # The sensors' error as it reaches the estimate: their readings with the calibrated sensitivity
        # divided out (1 uncalibrated), against the true torques.
        read = np.asarray(m.tau_sensor) / np.asarray(sim.torque_sensitivity)
        log["tau_error"][k] = read - np.asarray(m.tau_true)
        log["jacobian"][k] = np.ravel(m.jacobian)
        sim.command(controller.command)
        sim.step()
    return {"trial": spec["trial"], "metrics": metrics(log, ec["tare_window_s"]), "log": log}


def errors(estimate, reference, prefix=""):
    e = estimate - reference
    return {f"{prefix}force_max_error_n": np.abs(e[:, :3]).max(axis=0).tolist(),
            f"{prefix}force_rms_error_n": np.sqrt((e[:, :3] ** 2).mean(axis=0)).tolist(),
            f"{prefix}torque_max_error_nm": np.abs(e[:, 3:]).max(axis=0).tolist(),
            f"{prefix}torque_rms_error_nm": np.sqrt((e[:, 3:] ** 2).mean(axis=0)).tolist()}


def metrics(log, tare_window):
    """Errors from the tare's end on (the hand takes the tool there). The injected sensor error is tared
    in joint space over the same window as the estimate, for a like comparison; the raw (unfiltered)
    estimate carries the estimator's own tare."""
    t = log["t"][:, 0]
    window = slice(*np.searchsorted(t, tare_window))
    sl = slice(window.stop, None)

    result = errors(log["estimated"][sl], log["sensor"][sl])
    result.update(errors(log["estimated"][sl], log["true"][sl], "vs_true_"))
    result.update(errors(log["estimated_untared"][sl], log["sensor"][sl], "untared_"))
    result.update(errors(log["estimated_raw"][sl], log["sensor"][sl], "raw_"))
    jacobians = log["jacobian"][sl].reshape(-1, 6, 7)
    tau_error = log["tau_error"][sl] - log["tau_error"][window].mean(axis=0)
    injected = np.einsum("nij,nj->ni", np.linalg.pinv(np.transpose(jacobians, (0, 2, 1))), tau_error)
    result.update(errors(injected, np.zeros_like(injected), "injected_"))
    result["sensor_force_peak_n"] = np.abs(log["sensor"][sl, :3]).max(axis=0).tolist()
    result["sensor_torque_peak_nm"] = np.abs(log["sensor"][sl, 3:]).max(axis=0).tolist()
    return result


def run(cfg, out, trials, seed, executor=None, jobs=None, duration_s=None, progress=True):
    seeds = common.trial_seeds(seed, "estimation", trials)
    specs = [{"config": cfg, "seed": s, "trial": j} for j, s in enumerate(seeds)]
    if duration_s is not None:
        for spec in specs:
            spec["duration_s"] = duration_s
    results = common.run_trials(trial, specs, executor, jobs, progress, "estimation")
    for r in results:
        common.save_log(out / "logs" / "estimation", f"trial{r['trial']}", r["log"])
    summary = {"trials": trials}
    for key in results[0]["metrics"]:
        values = np.asarray([r["metrics"][key] for r in results])
        # Maxima are the largest over trials; RMS values combine the trials' mean squares.
        summary[key] = (values.max(axis=0) if "max" in key or "peak" in key
                        else np.sqrt((values**2).mean(axis=0))).tolist()
    noise = _noise_model()
    summary["injected_joint_torque_noise_std_nm"] = noise[0]
    summary["injected_joint_torque_bias_max_nm"] = noise[1]
    summary["injected_joint_torque_scale_error_max"] = noise[2]
    summary["torque_sensitivity_calibrated"] = bool(cfg["common"]["calibrate_torque_sensitivity"])
    summary["paper"] = PAPER
    common.write_json(out / "estimation.json", summary)
    figures(results[0]["log"], out)
    return summary


def _noise_model():
    import vamm.sim

    n = vamm.sim.SimulationOptions().torque_noise
    return np.asarray(n.noise_std).tolist(), np.asarray(n.bias_max).tolist(), float(n.scale_error_max)


def figures(log, out):
    plt = common.figure_module()
    t = log["t"][:, 0]
    for number, part, unit, name in ((7, slice(0, 3), "N", "force"), (8, slice(3, 6), "N m", "torque")):
        fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
        for i, ax in enumerate(axes):
            column = part.start + i
            error = log["estimated"][:, column] - log["sensor"][:, column]
            ax.plot(t, log["sensor"][:, column], "k", label="wrist sensor (ground truth)")
            ax.plot(t, log["estimated"][:, column], alpha=0.8,
                    label=f"estimated from joint torques (RMS error {np.sqrt((error**2).mean()):.2f} {unit})")
            ax.set(ylabel=f"{name} {'xyz'[i]} [{unit}]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, loc="upper right")
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(f"Estimated and measured {name}")
        fig.tight_layout()
        fig.savefig(out / f"fig{number}_estimation_{name}.png", dpi=110)
        plt.close(fig)


def table(summary):
    lines = ["| component | max error (ours) | max error (paper) | RMS error (ours) | RMS error (paper) | "
             "injected sensor error, max / RMS | raw estimate, max / RMS | untared estimate, max / RMS |",
             "|---|---|---|---|---|---|---|---|"]
    for kind, unit, digits in (("force", "N", 2), ("torque", "Nm", 3)):
        for i, axis in enumerate("xyz"):
            mx, rms = f"{kind}_max_error_{unit.lower()}", f"{kind}_rms_error_{unit.lower()}"
            lines.append(
                f"| {'translational' if kind == 'force' else 'rotational'} {axis} | "
                f"{summary[mx][i]:.{digits}f} {unit} | {PAPER[mx][i]:.{digits}f} {unit} | "
                f"{summary[rms][i]:.{digits}f} {unit} | {PAPER[rms][i]:.{digits}f} {unit} | "
                f"{summary['injected_' + mx][i]:.{digits}f} / {summary['injected_' + rms][i]:.{digits}f} | "
                f"{summary['raw_' + mx][i]:.{digits}f} / {summary['raw_' + rms][i]:.{digits}f} | "
                f"{summary['untared_' + mx][i]:.{digits}f} / {summary['untared_' + rms][i]:.{digits}f} |")
    noise = ", ".join(f"{x:g}" for x in summary["injected_joint_torque_noise_std_nm"])
    bias = ", ".join(f"{x:g}" for x in summary["injected_joint_torque_bias_max_nm"])
    scale = 100.0 * summary["injected_joint_torque_scale_error_max"]
    calibrated = " (calibrated with a known load)" if summary.get("torque_sensitivity_calibrated") else ""
    return (f"Table 3 ({summary['trials']} trials; injected joint-torque noise std [{noise}] N m, offsets up to "
            f"[{bias}] N m, sensitivity error up to {scale:g} %{calibrated}, one-cycle delay; estimate tared "
            f"in joint space at rest before contact)\n\n" + "\n".join(lines))

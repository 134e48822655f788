"""Turning a valve (beyond the paper, whose contact task is the door): the WMM grasps the rim of the
harness's handwheel (valve.xml: 250 mm) and turns it open on the reference of vamm.ValveTrajectory
planned from an *estimated* valve, its rim radius guessed too large and its hub placed so that the grasp
point is the one the robot sees. The planned circle then leaves the true one, the grasp holds the tool to
the true one, and compliance has to take up the difference, as in the door experiment (hinge radius
3 cm off).

Each trial draws the valve's running friction and the estimate's radius error from the config's ranges
and runs the three laws on that same draw:
  - ``position_control``: the same controller fed a zero wrench, holding the planned circle stiffly;
  - ``fixed``: the paper's fixed admittance (Table 2's nominal gains);
  - ``variable``: the paper's variable admittance (eq. 13-17).
The controller reads the joint-torque wrench estimate, tared at rest, and the base holds its pose. The
gripper closes at the end of the insertion; its grip holds by friction up to the harness's holding force
(grasp.xml: 235 N) and slips above it. Reported per law: the valve angle reached, whether the grasp
slipped, the peak force and torque on the grasp (the simulator's ground truth) from the grasp on, and the
largest gap between the planned and the held grasp point. Success: the
grasp kept and the valve turned at least the config's fraction of the planned angle."""

import numpy as np

from . import common

LAWS = ("position_control", "fixed", "variable")
LAW_NAMES = {"position_control": "position control (zero wrench fed)", "fixed": "fixed admittance (Table 2)",
             "variable": "variable admittance (eq. 13-17)"}


def law_parameters(law):
    """The controller's admittance for a law name; None for position control."""
    import vamm

    return {"position_control": None, "fixed": vamm.paper_nominal_gains(),
            "variable": vamm.paper_variable_parameters()}[law]


def estimated_valve(radius_error):
    """The robot's estimate of the harness's default valve: the grasp point right, the rim radius
    `radius_error` (m) too large, the hub moved down by as much so that the rim's top stays put."""
    import vamm

    true = vamm.ValveParameters()
    estimate = vamm.ValveParameters()
    estimate.rim_radius = true.rim_radius + radius_error
    estimate.hub_position = np.asarray(true.hub_position) - np.array([0.0, 0.0, radius_error])
    return vamm.Valve(estimate)


def trajectory_parameters(vc):
    import vamm

    parameters = vamm.ValveTrajectoryParameters()
    parameters.turn_angle = np.radians(vc["turn_deg"])
    parameters.turn_duration = vc["turn_duration_s"]
    return parameters


def grasp_start(vc):
    """When the gripper closes: at the end of the insertion, after the rest and the approach."""
    return vc["rest_s"] + vc["approach_s"] + trajectory_parameters(vc).insert_duration


def turn_start(vc):
    """When the turn begins: after the grip has closed and settled."""
    return grasp_start(vc) + vc["settle_s"]


def trial_end(vc):
    return turn_start(vc) + vc["turn_duration_s"] + vc["hold_s"]


def reference(vc, trajectory, start, t):
    """EE reference (position, wxyz, twist) at time t: rest, approach, insertion, grip, turn, hold."""
    import vamm

    rest, approach = vc["rest_s"], vc["approach_s"]
    if t < rest:
        return start[0], start[1], np.zeros(6)
    if t < rest + approach:
        pregrasp = trajectory.pregrasp_pose()
        return vamm.minimum_jerk_pose(start[0], start[1], pregrasp[0], pregrasp[1], t - rest, approach)
    turning = turn_start(vc)
    if t < turning:
        return trajectory.insertion(t - rest - approach)
    return trajectory.turn(t - turning)


def draw(vc, seed):
    """The trial's valve: running friction (N m) and the estimate's radius error (m), uniform in the
    config's ranges."""
    rng = np.random.default_rng(seed)
    return {"friction_nm": float(rng.uniform(*vc["friction_range_nm"])),
            "radius_error_m": float(rng.uniform(*vc["radius_error_range_m"]))}


def controller_for(config, wmm, law):
    """The experiments' controller (Sec. 4.2 gains, the stops kept) under `law`, the base holding the
    config's rows."""
    import vamm

    admittance = law_parameters(law)
    gains = {} if admittance is None else {"admittance": admittance}
    return vamm.Controller(wmm, base_rows=list(config["valve"]["base_rows"]),
                           ee_tracking_gain=config["tracking"]["ee_tracking_gain"],
                           base_tracking_gain=config["tracking"]["base_tracking_gain"],
                           joint_limits=common.joint_limits(config), **gains)


def valve_scene(friction_nm):
    import vamm.sim

    scene = vamm.sim.SceneSpec.valve_turning()
    scene.valve_dynamics = vamm.sim.ValveDynamics(friction=friction_nm)
    return scene


def turn(config, law, seed, friction_nm, radius_error_m, duration_s=None):
    """One run of `law` on a valve of running friction `friction_nm` planned with the radius
    `radius_error_m` too large; returns (metrics, log)."""
    import vamm

    vc = config["valve"]
    sim, wmm, p0, quat0, _ = common.start_at_paper_q0(config, seed, valve_scene(friction_nm))
    common.set_grip(sim, vc)  # the holding force outlasts resets
    trajectory = vamm.ValveTrajectory(estimated_valve(radius_error_m), trajectory_parameters(vc))
    controller = controller_for(config, wmm, law)
    compliant = law_parameters(law) is not None
    start = (p0, quat0)
    controller.reset(*start)
    rows = list(vc["base_rows"])
    base_reference, base_rate = np.asarray(sim.measurement.q)[rows].copy(), np.zeros(len(rows))
    tare = common.JointTorqueTare(vc["tare_window_s"])
    grasping = grasp_start(vc)
    dt = sim.control_period
    log = TurnLog(int(round(min(trial_end(vc), duration_s or np.inf) / dt)))
    for k in range(len(log.arrays["t"])):
        t = k * dt
        m = sim.measurement
        estimate = np.asarray(m.estimated_wrench) if tare.done and compliant else np.zeros(6)
        tare.update(sim, m, t)
        position, quat, twist = reference(vc, trajectory, start, t)
        status = controller.step(m.q, estimate, position, quat, twist, base_reference, base_rate, dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"valve {law}: controller {status} at t = {t:.3f} s")
        sim.command(controller.command)
        # The gripper closes once the insertion has arrived, and again each cycle until the rim is within
        # its capture (never again once the grip has slipped).
        if t >= grasping and not sim.grasped and not sim.grasp_slipped:
            sim.try_grasp()
        sim.step()
        log.record(k, sim, estimate, position)
    return metrics(log.arrays, grasping, vc, sim.grasp_slipped, friction_nm, radius_error_m), log.arrays


class TurnLog:
    """A run's per-cycle log: the measurement after the step, the valve, the grasp's wrench, the fed
    estimate, the reference, the gap from the planned to the true grasp point and the grasp's state."""

    COLUMNS = [("t", 1), ("q", 10), ("valve", 1), ("grasp_wrench", 6), ("estimated", 6), ("reference", 3),
               ("planned_gap", 1), ("grasped", 1)]

    def __init__(self, steps):
        import vamm

        self.arrays = {key: np.zeros((steps, n)) for key, n in self.COLUMNS}
        self.truth = vamm.Valve()  # the harness's valve, as valve.xml is

    def record(self, k, sim, estimate, reference):
        a, m = self.arrays, sim.measurement
        a["t"][k], a["q"][k], a["valve"][k] = m.time, m.q, sim.valve_angle
        a["grasp_wrench"][k], a["estimated"][k], a["reference"][k] = m.grasp_wrench, estimate, reference
        a["planned_gap"][k] = np.linalg.norm(reference - self.truth.grasp_position(sim.valve_angle))
        a["grasped"][k] = sim.grasped


def metrics(log, grasping, vc, slipped, friction_nm, radius_error_m):
    """The run's figures from the grasp on (t >= grasping: the grip's closing, the settle, the turn and
    the hold). The weld's wrench is zero once the grip has slipped, and its row of the slip holds the force
    that broke it; the planned-to-held gap counts while the grasp holds."""
    t = log["t"][:, 0]
    during = t >= grasping
    held = during & (log["grasped"][:, 0] > 0.5)
    wrench = log["grasp_wrench"][during]
    valve_deg = float(np.degrees(log["valve"][-1, 0]))
    slip_rows = np.flatnonzero(np.diff(log["grasped"][:, 0]) < 0)
    engaged = bool((log["grasped"][:, 0] > 0.5).any())
    return {"valve_deg": valve_deg, "grasp_engaged": engaged, "slipped": bool(slipped),
            "slip_time_s": float(t[slip_rows[0] + 1]) if slip_rows.size else None,
            "peak_force_n": float(np.linalg.norm(wrench[:, :3], axis=1).max(initial=0.0)),
            "peak_torque_nm": float(np.linalg.norm(wrench[:, 3:], axis=1).max(initial=0.0)),
            "planned_gap_mm": float(1e3 * log["planned_gap"][held, 0].max()) if held.any() else None,
            "success": bool(engaged and not slipped and valve_deg >= vc["success_turn_fraction"] * vc["turn_deg"]),
            "friction_nm": friction_nm, "radius_error_m": radius_error_m}


def trial(spec):
    result, log = turn(spec["config"], spec["law"], spec["seed"], spec["friction_nm"], spec["radius_error_m"],
                       spec.get("duration_s"))
    return {"law": spec["law"], "trial": spec["trial"], "metrics": result, "log": log}


def run(cfg, out, trials, seed, executor=None, jobs=None, duration_s=None, progress=True):
    vc = cfg["valve"]
    seeds = common.trial_seeds(seed, "valve", trials)
    specs = []
    for j, s in enumerate(seeds):
        valve = draw(vc, s)  # the same valve for the three laws of a trial: a paired comparison
        for law in LAWS:
            specs.append({"config": cfg, "law": law, "trial": j, "seed": s, "duration_s": duration_s, **valve})
    results = common.run_trials(trial, specs, executor, jobs, progress, "valve")
    for r in results:
        common.save_log(out / "logs" / "valve", f"{r['law']}_trial{r['trial']}", r["log"])
    summary = {"trials": trials, "turn_deg": vc["turn_deg"],
               "holding_force_n": _holding_force(vc), "trial_valves": [draw(vc, s) for s in seeds]}
    for law in LAWS:
        summary[law] = law_summary([r["metrics"] for r in results if r["law"] == law])
    common.write_json(out / "valve.json", summary)
    figures({r["law"]: r["log"] for r in results if r["trial"] == 0}, turn_start(vc), out)
    return summary


def law_summary(runs):
    keys = ("valve_deg", "peak_force_n", "peak_torque_nm", "planned_gap_mm")
    result = {"success_rate": float(np.mean([r["success"] for r in runs])),
              "slip_rate": float(np.mean([r["slipped"] for r in runs]))}
    # A run whose grasp never held has no planned-to-held gap (None): the statistics leave it out.
    result.update({key: common.mean_std([r[key] for r in runs if r[key] is not None]) for key in keys})
    result["per_trial"] = runs
    return result


def _holding_force(vc):
    """The grip's holding force the trials ran with: the config's, or the grasp file's."""
    import vamm.sim

    sim = vamm.sim.load("valve", options="ideal")
    common.set_grip(sim, vc)
    return float(sim.grip_holding_force)


def figures(logs, turning, out):
    plt = common.figure_module()
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for law, log in logs.items():
        t = log["t"][:, 0] - turning
        axes[0].plot(t, np.degrees(log["valve"][:, 0]), label=LAW_NAMES[law])
        axes[1].plot(t, np.linalg.norm(log["grasp_wrench"][:, :3], axis=1), label=LAW_NAMES[law])
        axes[2].plot(t, np.linalg.norm(log["grasp_wrench"][:, 3:], axis=1), label=LAW_NAMES[law])
    for ax, label in zip(axes, ("valve angle [deg]", "grasp force [N]", "grasp torque [N m]")):
        ax.set(ylabel=label)
        ax.grid(alpha=0.3)
    axes[1].set_yscale("symlog", linthresh=10.0)
    axes[2].set_yscale("symlog", linthresh=1.0)
    axes[0].legend(fontsize=8, loc="lower right")
    axes[-1].set(xlabel="time from the start of the turn [s]", xlim=(-1.0, None))
    fig.suptitle("Turning the valve, trial 0: angle and the grasp's force and torque (ground truth)")
    fig.tight_layout()
    fig.savefig(out / "fig_valve_turn.png", dpi=110)
    plt.close(fig)


def table(summary):
    lines = [f"Valve turning ({summary['trials']} trials per law, {summary['turn_deg']:g} deg planned; the "
             f"grip slips above {summary['holding_force_n']:g} N)", "",
             "| law | success | grasp slipped | valve turned [deg] | peak force [N] | peak torque [N m] | "
             "largest planned-to-held gap [mm] |", "|---|---|---|---|---|---|---|"]
    for law in LAWS:
        s = summary[law]
        lines.append(f"| {LAW_NAMES[law]} | {s['success_rate']:.0%} | {s['slip_rate']:.0%} | "
                     f"{common.fmt(s['valve_deg'], 1)} | {common.fmt(s['peak_force_n'], 1)} | "
                     f"{common.fmt(s['peak_torque_nm'], 2)} | {common.fmt(s['planned_gap_mm'], 1)} |")
    return "\n".join(lines)

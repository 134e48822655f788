"""Sec. 4.3 door opening in the simulator (Figs. 13-15, Table 5). The library's door sequencer plans
phases A-E (avoid, approach, grasp, press, push) and the base path around the box from the *estimated*
door; the controller (variable admittance by default, fixed for scenario1_fixed) tracks both
references in the harness's door scene and reads the joint-torque wrench estimate.

Estimated door and perception (config [door]): the plan's door has a hinge radius 3 cm longer and a
handle 2 cm lower than the true one. A robot sees the handle before grasping it, so the EE reference is
carried, during B, to the observed bar (true position plus a few mm of perception error); the hinge is
not visible from the handle, so the lever-press and swing arcs keep the plan's geometry carried with
it: their radius stays 3 cm too long and the admittance has to absorb the difference. When the grasp
misses (the perception error beyond the gripper's capture), the sequencer backs out to the pre-grasp
pose, the robot looks at the handle again (a new sight, drawn like the first) and the reference moves to
it while resting there, then inserts anew (door.grasp_attempts closings in all)."""

import numpy as np

from . import common
from .hand_guiding import LAWS, admittance_parameters

PAPER = {  # Table 5 (mean ± std over 4 trials); the text bounds the forces (< 30 N, < 0.6 N m)
    "scenario1": {"peak_mb_error_mm": [0.62, 0.11], "rms_mb_error_mm": [0.37, 0.07],
                  "peak_ee_force_n": [25.2, 3.4], "peak_ee_torque_nm": [0.56, 0.03]},
    "scenario2": {"peak_mb_error_mm": [0.64, 0.12], "rms_mb_error_mm": [0.35, 0.08],
                  "peak_ee_force_n": [23.5, 4.7], "peak_ee_torque_nm": [0.55, 0.03]},
    "scenario3": {"peak_mb_error_mm": [0.62, 0.15], "rms_mb_error_mm": [0.41, 0.06],
                  "peak_ee_force_n": [24.5, 3.9], "peak_ee_torque_nm": [0.55, 0.04]},
}
SCENARIOS = [("scenario1", 0, "variable"), ("scenario2", 1, "variable"), ("scenario3", 2, "variable"),
             ("scenario1_fixed", 0, "fixed")]
METRICS = ["peak_mb_error_mm", "rms_mb_error_mm", "peak_ee_force_n", "peak_ee_torque_nm",
           "min_obstacle_clearance_m", "door_angle_rad", "oscillation_force_pp_n", "oscillation_torque_pp_nm",
           "peak_ee_force_estimated_n", "peak_ee_torque_estimated_nm", "peak_ee_force_whole_trial_n",
           "peak_ee_torque_whole_trial_nm",
           "min_arm_sigma_de", "duration_s"]
# Kept per trial in door.json (its "per_trial" lists), so that sweeps over seeds count single trials.
PER_TRIAL_METRICS = ["peak_ee_force_n", "peak_ee_torque_nm", "peak_ee_torque_estimated_nm", "min_arm_sigma_de",
                     "door_angle_rad", "grasp_attempts"]
# The paper's bound on the door task's torque (Sec. 4.3: below 0.6 N m throughout).
PAPER_PEAK_TORQUE_NM = 0.6
# Phase E in the door's own axes (push_decomposition).
PUSH_METRICS = ["push_force_tangential_n", "push_force_radial_n", "push_force_vertical_n",
                "push_torque_lever_axis_nm", "push_torque_vertical_nm", "push_estimate_error_lever_axis_nm",
                "push_estimate_error_vertical_nm", "push_lever_angle_rad"]
# The hinge fitted to the lever axis point's path over phase E (hinge_fit), against the true door.
HINGE_METRICS = ["push_hinge_fit_error_mm", "push_hinge_fit_radius_error_mm", "push_hinge_fit_arc_deg",
                 "push_hinge_ready_error_mm", "push_hinge_ready_door_deg", "push_lever_settled_door_deg"]
# The EE reference off the held point's path at the end of E, and the door reference at the online
# re-plan of the swing (door.replan_swing; NaN without): reference_gap.
REPLAN_METRICS = ["push_reference_radial_gap_end_mm", "push_replan_door_deg"]


def layout(cfg, index, rng):
    """The true box (jittered by hand placement) and the robot's map of it (its ranging error)."""
    dc = cfg["door"]
    nominal = np.array([dc["obstacle_x_m"], dc["obstacle_y0_m"] + dc["obstacle_shift_m"] * index])
    true = nominal + rng.uniform(-dc["obstacle_jitter_m"], dc["obstacle_jitter_m"], 2)
    mapped = true + rng.uniform(-dc["obstacle_map_error_m"], dc["obstacle_map_error_m"], 2)
    return true, mapped


def estimated_door_parameters(cfg):
    import vamm

    dc = cfg["door"]
    p = vamm.DoorParameters()
    p.lever_axis_distance = p.lever_axis_distance + dc["hinge_radius_error_m"]
    p.lever_height = p.lever_height + dc["handle_height_error_m"]
    return p


def arm_conditioning(dc):
    """The controller's third level (vamm.ArmConditioning) from the door section: off at gain 0."""
    import vamm

    return vamm.ArmConditioning(gain=dc["arm_conditioning_gain"], damping=dc["arm_conditioning_damping"])


def lever_release(dc):
    """The sequencer's vamm.LeverReleaseParameters from the [door] section (off unless lever_release)."""
    import vamm

    release = vamm.LeverReleaseParameters()
    release.enabled = bool(dc["lever_release"])
    release.stop_duration = dc["lever_release_stop_s"]
    release.clear_door_angle = np.radians(dc["lever_release_clear_deg"])
    release.rest_angle = dc["lever_release_rest_rad"]
    release.return_duration = dc["lever_release_return_s"]
    return release


def _set_fields(target, overrides, what, path=""):
    """target with the fields that overrides names set, nested as target's own fields are (e.g.
    {"rotational": {"b_min": 2.5}}); an unknown name raises ValueError naming it, after `what`."""
    for name, value in (overrides or {}).items():
        if name.startswith("_") or not hasattr(target, name) or callable(getattr(target, name)):
            raise ValueError(f"{what}: {type(target).__name__} has no field '{path}{name}'")
        if isinstance(value, dict):
            value = _set_fields(getattr(target, name), value, what, f"{path}{name}.")
        setattr(target, name, value)
    return target


def door_dynamics(overrides=None):
    """vamm.sim.DoorDynamics, door.xml's with overrides by field name (plain data, as the config holds
    them: {"closer_preload": 0.0, "closer_rate": 0.0} is a door without a closer). An unknown field raises
    ValueError naming it; the simulation refuses bad values when it loads the scene."""
    import vamm.sim

    return _set_fields(vamm.sim.DoorDynamics(), overrides, "door.dynamics")


# Sensing variants of the harness (SENSING): the default sensor model, the ideal one, and the default with
# one of its error sources removed, to attribute the wrench the tool carries to its causes.
SENSING = ["default", "ideal", "no_torque_bias", "no_torque_scale_error", "no_torque_noise", "no_model_errors"]


def sensing_options(name, estimator=None):
    """vamm.sim.SimulationOptions of one SENSING variant, its wrench estimator's configuration with the
    fields of `estimator` (door.estimator: e.g. {"cutoff_hz": 5.0}) replaced."""
    import vamm.sim

    if name not in SENSING:
        raise ValueError(f"sensing {name!r}: expected one of {SENSING}")
    options = vamm.sim.SimulationOptions.ideal() if name == "ideal" else _sensor_errors(name)
    options.estimator = _set_fields(options.estimator, estimator, "door.estimator")
    return options


def _sensor_errors(name):
    """The default sensor model with the error source that SENSING's `name` removes removed."""
    import vamm.sim

    options = vamm.sim.SimulationOptions()
    noise, errors = options.torque_noise, options.model_errors
    if name == "no_torque_bias":
        noise.bias_max = np.zeros(7)
    if name == "no_torque_scale_error":
        noise.scale_error_max = 0.0
    if name == "no_torque_noise":
        noise.noise_std = np.zeros(7)
    if name == "no_model_errors":
        errors.mass_fraction, errors.com_offset = 0.0, 0.0
    options.torque_noise, options.model_errors = noise, errors
    return options


def law_parameters(law, overrides=None):
    """The law's paper parameters with overrides applied, nested as the parameters are: e.g.
    {"rotational": {"b_min": 2.5}} for the variable law's eq. 16 floor on B_O, or {"gamma": 0.3}. Plain
    data rather than a parameters object, so that a spec carrying it pickles and runs on any Executor.
    An unknown field raises ValueError naming it."""
    return _set_fields(admittance_parameters(law), overrides, f"admittance override of the {law} law")


def prepare(spec):
    """What a door trial starts from, drawn in the trial's order from its seed: the layout (true box and
    map), the scene and its sensors (spec's sensing), the controller on the paper's q0 (the law's paper
    parameters with spec's, else the configuration's, admittance overrides: see law_parameters), the
    sequencer's plan from the estimated door, and the handle as seen before each grasp attempt (offsets[a]
    = observed bar - planned grasp point, door.grasp_attempts of them)."""
    import types

    import vamm
    import vamm.sim

    cfg, index, law = spec["config"], spec["index"], spec["law"]
    dc = cfg["door"]
    unknown = sorted(set(dc["admittance"]) - set(LAWS))
    if unknown:
        raise ValueError(f"door.admittance: no law '{unknown[0]}' ({', '.join(LAWS)})")
    rng = np.random.default_rng(spec["seed"])
    true_box, mapped_box = layout(cfg, index, rng)
    size = dc["obstacle_size_m"]
    scene = vamm.sim.SceneSpec.door_opening()
    scene.door_dynamics = door_dynamics(dc["dynamics"])
    scene.obstacles = [vamm.sim.BoxObstacle(x=true_box[0], y=true_box[1], yaw=0.0, length=size, width=size,
                                            height=dc["obstacle_height_m"])]
    options = sensing_options(spec.get("sensing", "default"), dc["estimator"])
    sim = vamm.sim.load(scene, options, seed=spec["seed"])
    common.set_grip(sim, dc)
    sim.reset(vamm.sim.Simulation.paper_q0())
    common.calibrate_sensors(sim, cfg)
    wmm = common.wmm_model(sim, cfg)
    q = sim.measurement.q
    pose0 = wmm.ee_pose(q)
    p0, quat0 = pose0[:3, 3].copy(), common.quat_from_matrix(pose0[:3, :3])
    gains = law_parameters(law, spec.get("admittance", dc["admittance"].get(law)))
    controller = vamm.Controller(wmm, gains, base_rows=dc["base_rows"],
                                 ee_tracking_gain=dc["ee_tracking_gain"],
                                 base_tracking_gain=dc["base_tracking_gain"],
                                 arm_conditioning=arm_conditioning(dc), joint_limits=common.joint_limits(cfg))
    controller.reset(p0, quat0)

    true_door = vamm.Door()
    planned_door = vamm.Door(estimated_door_parameters(cfg))
    parameters = vamm.DoorSequencerParameters()
    trajectory = parameters.trajectory
    trajectory.swing_angle = np.radians(dc["swing_angle_deg"])
    parameters.trajectory = trajectory
    parameters.base_follow_fraction = dc["base_follow_fraction"]
    parameters.grasp_attempts = dc["grasp_attempts"]
    parameters.lever_release = lever_release(dc)
    sequencer = vamm.DoorSequencer(planned_door, parameters)
    replanner = None
    if dc["replan_swing"]:
        replan = vamm.SwingReplannerConfig()
        replan.blend_duration = dc["replan_blend_s"]
        replanner = vamm.SwingReplanner(planned_door, replan)
    sequencer.add_obstacle(vamm.GroundBox(mapped_box, [size / 2.0, size / 2.0]))
    # The base stops where the EE keeps its initial planar offset from the base at the grasp, shifted
    # toward the hinge side by base_hinge_offset_m (config [door]), so that the arm reaching through the
    # doorway during the swing keeps clear of the latch-side jamb.
    reach = p0[:2] - np.asarray(q[:2])
    toward_hinge = -np.asarray(planned_door.panel_direction(0.0))[:2]
    goal = (np.asarray(planned_door.grasp_position(0.0, 0.0))[:2] - reach
            + dc["base_hinge_offset_m"] * toward_hinge)
    plan = sequencer.plan(p0, quat0, np.asarray(q[:3]), goal)
    if not plan.ok:
        raise RuntimeError(f"door {spec['name']}: plan {plan}")
    # The sights of the handle before each grasp attempt; the later ones are drawn after the first so that
    # the first (and every trial whose first grasp engages) does not depend on grasp_attempts.
    planned_grasp = planned_door.grasp_position(0.0, 0.0)
    true_grasp, sigma = true_door.grasp_position(0.0, 0.0), dc["perception_sigma_m"]
    offsets = [true_grasp + rng.normal(0.0, sigma, 3) - planned_grasp for _ in range(dc["grasp_attempts"])]
    return types.SimpleNamespace(
        sim=sim, wmm=wmm, controller=controller, true_door=true_door, planned_door=planned_door,
        sequencer=sequencer, replanner=replanner, trajectory=trajectory, true_box=true_box,
        mapped_box=mapped_box, size=size, offsets=offsets,
        approach_duration=sequencer.nominal_duration(vamm.DoorPhase.APPROACH))


def ee_reference(setup, approach_start):
    """The EE reference position and twist of this cycle: the sequencer's, carried during B by a
    minimum-jerk blend (from approach_start, None before B) to the observed bar; after a missed grasp,
    from the last sight to the new one over the re-approach's rest at the pre-grasp pose."""
    sequencer = setup.sequencer
    attempt = sequencer.grasp_attempt
    start = np.zeros(3)
    if attempt > 1:
        s, rate = common.minimum_jerk(sequencer.time, sequencer.reobserve_start,
                                      sequencer.parameters.reobserve_duration)
        start = setup.offsets[attempt - 2]
    elif approach_start is None:
        s, rate = 0.0, 0.0
    else:
        s, rate = common.minimum_jerk(sequencer.time, approach_start, setup.approach_duration)
    change = setup.offsets[attempt - 1] - start
    twist = np.asarray(sequencer.ee_twist).copy()
    twist[:3] += rate * change
    return sequencer.ee_position + start + s * change, twist


def trial(spec):
    """One door trial. spec: config, name, index (scenario), law, seed, trial, and optionally sensing
    (one of SENSING; default "default") and admittance (overrides of the law's paper parameters, as
    law_parameters takes them; default the configuration's door.admittance for the law)."""
    import vamm

    cfg = spec["config"]
    dc = cfg["door"]
    setup = prepare(spec)
    sim, controller, sequencer = setup.sim, setup.controller, setup.sequencer
    true_door, true_box, mapped_box, size = setup.true_door, setup.true_box, setup.mapped_box, setup.size
    approach_duration = setup.approach_duration
    insert_duration = setup.trajectory.insert_duration
    tare_cycles = int(round(TARE_DURATION_S / sim.control_period))
    start_tare, pre_grasp_tare, torque_offset = Tare(tare_cycles), Tare(tare_cycles), np.zeros(7)
    path_waypoints = np.asarray(sequencer.base_path.waypoints)

    dt = sim.control_period
    steps = int(round(dc["duration_limit_s"] / dt))
    names = [("t", 1), ("phase", 1), ("ee_ref", 3), ("ee", 3), ("base_ref", 3), ("base", 3), ("true", 6),
             ("estimated", 6), ("contact", 6), ("grasp", 6), ("door", 1), ("lever", 1), ("clearance", 1),
             ("stiffness", 6), ("grasp_error", 2), ("lever_axis", 3), ("lever_point", 3),
             ("ref_lever_point", 3), ("lever_settled", 1)]
    log = {k: np.zeros((steps, n)) for k, n in names}
    log["q"] = np.zeros((steps, 10))  # joint positions, for the replayed video (video.py)
    letters = "-ABCDE"
    approach_start = None
    grasped = released = False
    count = 0
    for k in range(steps):
        m = sim.measurement
        # The gripper closes in C, at rest at the end of the insertion (Fig. 13a), not as soon as the
        # moving tool passes within the capture tolerance of the bar during B.
        if sequencer.phase == vamm.DoorPhase.GRASP and not sim.grasped:
            sim.try_grasp()
        grasped = grasped or sim.grasped
        released = released or not sim.latched
        update = sequencer.update(dt, sim.grasped, not sim.latched)
        if not update.ok:
            raise RuntimeError(f"door {spec['name']}: sequencer {update}")
        phase = sequencer.phase
        if phase == vamm.DoorPhase.APPROACH and approach_start is None:
            approach_start = sequencer.time
        tool_position, tool_orientation = sim.tool_pose
        if setup.replanner is not None:
            # The plan's frame is the world less the sight of the handle the reference is carried by.
            offset = setup.offsets[sequencer.grasp_attempt - 1]
            in_plan = np.asarray(tool_position) - offset
            replan_status = setup.replanner.update(sequencer, in_plan, tool_orientation)
            if not replan_status.ok:
                raise RuntimeError(f"door {spec['name']}: replanner {replan_status}")
        ee_ref, twist = ee_reference(setup, approach_start)
        base_ref, base_rate = np.asarray(sequencer.base_pose), np.asarray(sequencer.base_rate)
        rows = dc["base_rows"]
        # The joint torque sensors' offsets would read as a wrench (up to ~1 N m about the tool axis
        # with the arm reaching for the handle) that turns the tool by several degrees through the
        # orientation admittance. Like a robot taring its force sensing before contact, the mean residual
        # tau_model - tau_sensor over the last 0.15 s at rest at the pre-grasp pose, nothing touching the
        # tool, becomes the estimator's joint torque offset (from the next measurement on). Taring in
        # joint space removes the offsets at every later pose; a wrench tared at this pose would not.
        # With door.tare_at_start the robot zeroes its torque sensing the same way over its first 0.15 s,
        # at the start pose, as a robot does before it moves: A and B's approach then run without the
        # offsets, which the orientation admittance would follow on the way to the handle (and the arm's
        # self-motion with it). The tare at the pre-grasp pose replaces it.
        residual = np.asarray(m.torque_residual)
        if dc["tare_at_start"] and start_tare.add(residual):
            torque_offset = set_tare(sim, start_tare, spec)
        tare_from = (None if approach_start is None
                     else approach_start + approach_duration - insert_duration - TARE_DURATION_S)
        if tare_from is not None and sequencer.time >= tare_from and pre_grasp_tare.add(residual):
            torque_offset = set_tare(sim, pre_grasp_tare, spec)
        wrench = np.asarray(m.estimated_wrench)
        status = controller.step(m.q, wrench, ee_ref, sequencer.ee_orientation, twist,
                                 base_ref[rows], base_rate[rows], dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"door {spec['name']}: controller {status} at t = {m.time:.3f} s")
        log["t"][k] = m.time
        log["phase"][k] = max(letters.find(phase.letter), 0)
        log["ee_ref"][k], log["ee"][k] = ee_ref, sim.tool_pose[0]
        log["base_ref"][k], log["base"][k] = base_ref, sim.base_pose
        log["true"][k], log["estimated"][k] = m.true_wrench, wrench
        log["contact"][k], log["grasp"][k] = m.contact_wrench, m.grasp_wrench
        log["door"][k], log["lever"][k] = sim.door_angle, sim.lever_angle
        log["lever_settled"][k] = sequencer.lever_settled
        log["lever_axis"][k] = true_door.lever_axis(sim.door_angle)
        # The lever axis point the held tool implies, and the one the EE reference implies (the same
        # lever arm): on circles about the hinge whatever the lever angle.
        log["lever_point"][k] = setup.planned_door.lever_axis_point_held(tool_position, tool_orientation)
        log["ref_lever_point"][k] = setup.planned_door.lever_axis_point_held(ee_ref, sequencer.ee_orientation)
        log["q"][k] = sim.q
        log["clearance"][k] = sim.base_obstacle_clearance
        log["grasp_error"][k] = sim.grasp_distance, sim.grasp_angle
        gains = controller.report.admittance_gains
        log["stiffness"][k] = np.concatenate([np.ravel(gains.translational.stiffness),
                                              np.ravel(gains.rotational.stiffness)])
        count = k + 1
        if sequencer.finished or phase == vamm.DoorPhase.ABORTED:
            break
        sim.command(controller.command)
        sim.step()
    log = {key: value[:count] for key, value in log.items()}
    log["planned_path"] = path_waypoints
    log["obstacle_true"] = true_box
    log["obstacle_mapped"] = mapped_box
    log["obstacle_size"] = np.array([size])
    log["torque_offset"] = torque_offset
    log["hinge"] = np.asarray(true_door.hinge_position)
    log["replan_door"] = np.array([setup.replanner.replan_door_angle if setup.replanner is not None
                                   and setup.replanner.replanned else np.nan])
    log["tool_length"] = np.array([sim.geometry.tool_length])
    result_metrics = metrics(log, cfg)
    finished = sequencer.phase == vamm.DoorPhase.DONE
    slipped = sim.grasp_slipped  # the grip let go above its holding force (grasp.xml)
    success = bool(finished and grasped and not slipped and released
                   and log["door"].max() >= np.radians(dc["success_door_angle_deg"])
                   and result_metrics["min_obstacle_clearance_m"] > 0.0)
    result_metrics.update({"grasped": grasped, "grasp_slipped": slipped, "latch_released": released,
                           "finished": finished,
                           "final_phase": str(sequencer.phase), "grasp_attempts": sequencer.grasp_attempt})
    return {"name": spec["name"], "trial": spec["trial"], "success": success, "metrics": result_metrics,
            "log": log}


TARE_DURATION_S = 0.15  # each tare's window (DoorTrialConfig.tare_duration in the C++ trial)


class Tare:
    """The mean residual tau_model - tau_sensor of a tare, one sample per cycle."""

    def __init__(self, cycles):
        self.cycles, self.samples = cycles, []

    def add(self, residual):
        """Adds a residual while the tare is short of samples; True when this one completes it."""
        if len(self.samples) >= self.cycles:
            return False
        self.samples.append(residual)
        return len(self.samples) == self.cycles


def set_tare(sim, tare, spec):
    """A completed tare's mean residual as the estimator's joint torque offset, which it returns."""
    import vamm

    offset = np.mean(tare.samples, axis=0)
    if sim.set_torque_offset(offset) != vamm.Status.OK:
        raise RuntimeError(f"door {spec['name']}: the tare is not finite")
    return offset


def rollout(spec):
    """A kinematic dry run of one trial's plan, as a robot could run it before moving: the same layout,
    plan and observed handle as trial(spec), the controller on zero wrench, q integrated from its
    command (no dynamics, no compliance, no sensing), the grasp taken as engaged once C begins and the
    latch as released once the lever reference passes the planned door's release. Returns the least
    arm sigma_min over D-E (as metrics' min_arm_sigma_de), the largest distance of the EE (the model's
    forward kinematics) from its reference, and the phase it ended in."""
    import vamm

    setup = prepare(spec)
    sequencer, controller, wmm = setup.sequencer, setup.controller, setup.wmm
    rows = spec["config"]["door"]["base_rows"]
    dt = setup.sim.control_period
    q = np.asarray(setup.sim.measurement.q, dtype=float).copy()
    contact = (vamm.DoorPhase.GRASP, vamm.DoorPhase.PRESS, vamm.DoorPhase.PUSH, vamm.DoorPhase.DONE)
    approach_start, contact_q, ee_error = None, [], 0.0
    for _ in range(int(round(spec["config"]["door"]["duration_limit_s"] / dt))):
        grasped = sequencer.phase in contact
        released = sequencer.phase == vamm.DoorPhase.PUSH or (
            sequencer.phase == vamm.DoorPhase.PRESS
            and setup.planned_door.lever_past_release(sequencer.lever_reference))
        if not sequencer.update(dt, grasped, released).ok:
            raise RuntimeError(f"door rollout {spec['name']}: sequencer")
        phase = sequencer.phase
        if phase == vamm.DoorPhase.APPROACH and approach_start is None:
            approach_start = sequencer.time
        if sequencer.finished or phase == vamm.DoorPhase.ABORTED:
            break
        ee_ref, twist = ee_reference(setup, approach_start)
        base_ref, base_rate = np.asarray(sequencer.base_pose), np.asarray(sequencer.base_rate)
        status = controller.step(q, np.zeros(6), ee_ref, sequencer.ee_orientation, twist, base_ref[rows],
                                 base_rate[rows], dt)
        if status != vamm.Status.OK:
            raise RuntimeError(f"door rollout {spec['name']}: controller {status}")
        ee_error = max(ee_error, float(np.linalg.norm(np.asarray(wmm.ee_pose(q))[:3, 3] - ee_ref)))
        if phase in (vamm.DoorPhase.PRESS, vamm.DoorPhase.PUSH):
            contact_q.append(q[3:].copy())
        q = q + np.asarray(wmm.coordinate_rates(q, controller.command)) * dt
    sigma = arm_sigma_min(np.array(contact_q), setup.sim.geometry.tool_length).min() if contact_q else np.inf
    return {"min_arm_sigma_de": float(sigma), "max_ee_error_m": ee_error, "final_phase": str(sequencer.phase)}


def oscillation(signal, t, cutoff_hz):
    """Peak-to-peak, largest over the columns, of the part of signal above cutoff_hz."""
    from scipy import signal as sp

    if len(t) < 200:
        return float("nan")
    fs = 1.0 / float(np.median(np.diff(t)))
    sos = sp.butter(2, cutoff_hz, btype="highpass", fs=fs, output="sos")
    high = sp.sosfiltfilt(sos, signal, axis=0)
    return float((high.max(axis=0) - high.min(axis=0)).max())


def swing_axes(log, rows):
    """The door's own horizontal axes at the tool point, for the log's rows: the unit radial direction from
    the true hinge axis, the unit tangential one (the door's opening direction), and the distance."""
    radial = log["ee"][rows, :2] - log["hinge"][:2]
    distance = np.linalg.norm(radial, axis=1)
    radial = radial / distance[:, None]
    return radial, np.stack([-radial[:, 1], radial[:, 0]], axis=1), distance


def push_decomposition(log):
    """Phase E in the door's own axes, to tell what the gains set from what the door sets:
    - the true force at its peak, split into tangential (the door's resistance: closer, damping,
      friction), radial (the plan's hinge-radius mismatch) and vertical magnitudes, in N;
    - the mean true torque about the lever axis (the lever's return spring, held pressed) and about the
      vertical (the plan's turn against the door's), and the estimate's mean error about each, in N m;
    - the mean lever angle, in rad."""
    e = log["phase"][:, 0] == 5
    if not e.any():
        return {key: float("nan") for key in PUSH_METRICS}
    force, torque = log["true"][e, :3], log["true"][e, 3:]
    radial, tangential, _ = swing_axes(log, e)
    i = int(np.argmax(np.linalg.norm(force, axis=1)))
    axis = log["lever_axis"][e]  # unit vectors (Door.lever_axis)
    error = log["estimated"][e, 3:] - torque
    return {
        "push_force_tangential_n": float(abs(force[i, :2] @ tangential[i])),
        "push_force_radial_n": float(abs(force[i, :2] @ radial[i])),
        "push_force_vertical_n": float(abs(force[i, 2])),
        "push_torque_lever_axis_nm": float(abs((torque * axis).sum(axis=1).mean())),
        "push_torque_vertical_nm": float(abs(torque[:, 2].mean())),
        "push_estimate_error_lever_axis_nm": float((error * axis).sum(axis=1).mean()),
        "push_estimate_error_vertical_nm": float(error[:, 2].mean()),
        "push_lever_angle_rad": float(log["lever"][e, 0].mean()),
    }


def hinge_fit(log):
    """The hinge as a robot could find it from its own motion: vamm.HingeEstimator (least-squares circle)
    over phase E on the lever axis point the held tool implies (Door.lever_axis_point_held of the measured
    tool pose; the grasp point itself spirals as the lever keeps turning), from the cycles on which the
    lever reference stands still for good (DoorSequencer.lever_settled), as vamm.SwingReplanner takes
    them: the implied point is off by the grip's offset along the bar times the lever's turn. At the end
    of E: the centre's distance from the true hinge axis, the radius less the point's mean distance from
    that axis, in mm, and the arc it spans. When it first became ready, as the online re-plan (door.replan_swing) takes it:
    the centre's distance from the true axis and the door's angle then; and the door's angle when the
    lever settled, where the fit starts. NaN where it never became ready."""
    import vamm

    estimator = vamm.HingeEstimator()
    e = (log["phase"][:, 0] == 5) & (log["lever_settled"][:, 0] > 0)
    hinge, ready = log["hinge"][:2], {}
    for point, door_angle in zip(log["lever_point"][e, :2], log["door"][e, 0]):
        estimator.add(point)
        if estimator.ready and not ready:
            error = np.linalg.norm(np.asarray(estimator.center) - hinge)
            ready = {"push_hinge_ready_error_mm": float(error * 1e3),
                     "push_hinge_ready_door_deg": float(np.degrees(door_angle))}
    if not estimator.ready:
        return {key: float("nan") for key in HINGE_METRICS}
    distance = np.linalg.norm(log["lever_point"][e, :2] - hinge, axis=1).mean()
    return {"push_hinge_fit_error_mm": float(np.linalg.norm(np.asarray(estimator.center) - hinge) * 1e3),
            "push_hinge_fit_radius_error_mm": float((estimator.radius - distance) * 1e3),
            "push_hinge_fit_arc_deg": float(np.degrees(estimator.arc)),
            "push_lever_settled_door_deg": float(np.degrees(log["door"][e, 0][0])), **ready}


def reference_gap(log):
    """How far the EE reference is off the held point's path at the end of E: the radius about the true
    hinge axis of the lever axis point the reference implies less the one the tool implies, in mm
    (+: outside), radially, where the plan's geometry shows (along the path the door only lags or leads
    the reference), from the lever axis points, where the lever's own lag does not show. And the door
    reference at the online re-plan, in deg. NaN where there is no E, or no re-plan."""
    e = np.flatnonzero(log["phase"][:, 0] == 5)
    gap = float("nan")
    if len(e):
        radius = lambda points: np.linalg.norm(points[e[-1], :2] - log["hinge"][:2])  # noqa: E731
        gap = float((radius(log["ref_lever_point"]) - radius(log["lever_point"])) * 1e3)
    return {"push_reference_radial_gap_end_mm": gap,
            "push_replan_door_deg": float(np.degrees(log["replan_door"][0]))}


def arm_sigma_min(q_arm, tool_length):
    """Smallest singular value of the Gen3's 6 x 7 Jacobian at the tool point (rows [v; w]), one per row
    of q_arm (n x 7): how well the joint torques observe a wrench at the tool. The estimator's
    (J^T)^+ amplifies a joint-torque error by up to 1 / sigma_min, and damps it below its threshold (0.1)."""
    import vamm

    chain = vamm.Chain.gen3(float(tool_length))
    q_arm = np.atleast_2d(q_arm)
    if not len(q_arm):
        return np.zeros(0)
    jacobians = np.stack([np.asarray(chain.jacobian(q)) for q in q_arm])
    return np.linalg.svd(jacobians, compute_uv=False)[:, -1]


def metrics(log, cfg):
    import vamm

    t = log["t"][:, 0]
    mb = np.linalg.norm(log["base_ref"][:, :2] - log["base"][:, :2], axis=1) * 1e3
    de = log["phase"][:, 0] >= 4
    cutoff = cfg["door"]["oscillation_cutoff_hz"]
    force = np.linalg.norm(log["true"][:, :3], axis=1)
    torque = np.linalg.norm(log["true"][:, 3:], axis=1)
    # Peaks of the door manipulation (D-E, lever and swing) as Table 5 reports them; the engagement of
    # the simulated grasp weld in B-C is an impulsive snap of the harness, reported apart.
    return {
        "peak_mb_error_mm": float(mb.max()), "rms_mb_error_mm": float(np.sqrt((mb**2).mean())),
        "peak_ee_force_n": float(force[de].max()) if de.any() else float("nan"),
        "peak_ee_torque_nm": float(torque[de].max()) if de.any() else float("nan"),
        "peak_ee_force_whole_trial_n": float(force.max()),
        "peak_ee_torque_whole_trial_nm": float(torque.max()),
        "peak_ee_force_estimated_n": float(np.linalg.norm(log["estimated"][de, :3], axis=1).max()) if de.any()
        else float("nan"),
        # As the paper measured its door task: with the joint-torque-based estimate (Sec. 4.1), not a sensor.
        "peak_ee_torque_estimated_nm": float(np.linalg.norm(log["estimated"][de, 3:], axis=1).max())
        if de.any() else float("nan"),
        "min_obstacle_clearance_m": float(log["clearance"][:, 0].min()),
        # The arm's wrench observability over D-E (see arm_sigma_min): the least sigma_min of J.
        "min_arm_sigma_de": float(arm_sigma_min(log["q"][de, 3:], log["tool_length"][0]).min()) if de.any()
        else float("nan"),
        "door_angle_rad": float(log["door"][:, 0].max()),
        "stop_distance_min_rad": common.stop_distance_min(log["q"][:, 3:],
                                                         vamm.Chain.gen3(float(log["tool_length"][0]))),
        "oscillation_force_pp_n": oscillation(log["estimated"][de, :3], t[de], cutoff),
        "oscillation_torque_pp_nm": oscillation(log["estimated"][de, 3:], t[de], cutoff),
        "duration_s": float(t[-1]),
        "base_travel_m": (log["base"][:, :2].max(axis=0) - log["base"][:, :2].min(axis=0)).tolist(),
        **push_decomposition(log),
        **hinge_fit(log),
        **reference_gap(log),
    }


def run(cfg, out, trials, seed, executor=None, jobs=None, duration_s=None, progress=True):
    specs = []
    seeds = common.trial_seeds(seed, "door", trials * len(SCENARIOS))
    for i, (name, index, law) in enumerate(SCENARIOS):
        for j in range(trials):
            # The fixed-law run of scenario 1 meets the very same layouts and sensors as the variable one.
            same = seeds[j] if law == "fixed" else seeds[i * trials + j]
            specs.append({"config": cfg, "name": name, "index": index, "law": law, "seed": same, "trial": j})
    results = common.run_trials(trial, specs, executor, jobs, progress, "door")
    summary = {"trials_per_scenario": trials}
    for name, _, law in SCENARIOS:
        mine = [r for r in results if r["name"] == name]
        for r in mine:
            common.save_log(out / "logs" / "door", f"{name}_trial{r['trial']}", r["log"])
        block = {"success_rate": float(np.mean([r["success"] for r in mine])), "law": law,
                 "successes": int(sum(r["success"] for r in mine)), "trials": len(mine),
                 "regrasped": int(sum(r["metrics"]["grasp_attempts"] > 1 for r in mine))}
        for key in METRICS + PUSH_METRICS + HINGE_METRICS + REPLAN_METRICS:
            block[key] = common.mean_std([r["metrics"][key] for r in mine])
        block["stop_distance_min_rad"] = min(r["metrics"]["stop_distance_min_rad"] for r in mine)
        block["base_travel_m"] = np.mean([r["metrics"]["base_travel_m"] for r in mine], axis=0).tolist()
        failure_keys = ("grasped", "grasp_slipped", "latch_released", "finished", "final_phase", "grasp_attempts")
        block["failures"] = [{k: r["metrics"][k] for k in failure_keys} for r in mine if not r["success"]]
        block["per_trial"] = [{"trial": r["trial"], "success": bool(r["success"]),
                               **{k: r["metrics"][k] for k in PER_TRIAL_METRICS}} for r in mine]
        summary[name] = block
    variable = summary["scenario1"]["peak_ee_force_n"][0]
    summary["fixed_to_variable_peak_force_ratio"] = summary["scenario1_fixed"]["peak_ee_force_n"][0] / variable
    summary["peak_torque_arm_sigma_correlation"] = sigma_torque_correlation(results)
    summary["paper"] = PAPER
    common.write_json(out / "door.json", summary)
    figures(results, out, cfg)
    return summary


def sigma_torque_correlation(results):
    """Pearson correlation, over every trial of the run, of the least arm sigma_min in D-E with the peak
    D-E torque (nan for fewer than 3 trials): how much of the torque's spread is wrench observability."""
    pairs = np.array([[r["metrics"]["min_arm_sigma_de"], r["metrics"]["peak_ee_torque_nm"]] for r in results])
    pairs = pairs[np.isfinite(pairs).all(axis=1)]
    if len(pairs) < 3 or np.ptp(pairs[:, 0]) == 0.0 or np.ptp(pairs[:, 1]) == 0.0:
        return float("nan")
    return float(np.corrcoef(pairs.T)[0, 1])


PHASE_COLOURS = {1: "#dde7f5", 2: "#e4f2dd", 3: "#f6ecd4", 4: "#f5dcdc", 5: "#e9def3"}
PHASE_NAMES = {1: "A avoid", 2: "B approach", 3: "C grasp", 4: "D press", 5: "E push"}
CHASSIS_FOOTPRINT_M = (0.72, 0.60)  # wmm.xml: the chassis box, length x width


def shade_phases(ax, log, labels=True):
    """Phases A-E of the sequencer as shaded bands over time, lettered along the top edge."""
    t, phase = log["t"][:, 0], log["phase"][:, 0]
    for number, letter in enumerate("ABCDE", start=1):
        inside = phase == number
        if inside.any():
            lo, hi = t[inside].min(), t[inside].max()
            ax.axvspan(lo, hi, color=PHASE_COLOURS[number], zorder=0, lw=0)
            if labels:
                ax.text(0.5 * (lo + hi), 1.0, letter, transform=ax.get_xaxis_transform(), ha="center",
                        va="bottom", fontsize=9, fontweight="bold")


def phase_legend_handles():
    import matplotlib.patches as patches

    return [patches.Patch(color=PHASE_COLOURS[n], label=PHASE_NAMES[n]) for n in PHASE_NAMES]


def draw_box(ax, center, size, **style):
    import matplotlib.patches as patches

    ax.add_patch(patches.Rectangle((center[0] - size / 2, center[1] - size / 2), size, size, **style))


def draw_footprint(ax, pose, **style):
    """The chassis outline to scale at base pose (x, y, theta)."""
    import matplotlib.patches as patches

    length, width = CHASSIS_FOOTPRINT_M
    x, y, yaw = (float(v) for v in pose[:3])
    c, s = np.cos(yaw), np.sin(yaw)
    corner = (x - c * length / 2 + s * width / 2, y - s * length / 2 - c * width / 2)
    ax.add_patch(patches.Rectangle(corner, length, width, angle=np.degrees(yaw), fill=False, **style))


def draw_door(ax, log):
    """The wall line and the panel, closed and at its largest opening, from the scene's placement."""
    import vamm
    import vamm.sim

    placement = vamm.sim.SceneSpec.door_opening().door_placement
    width = vamm.DoorParameters().panel_width
    hinge = np.array([placement.x, placement.y])
    along = np.array([np.cos(placement.yaw), np.sin(placement.yaw)])  # closed panel, hinge to free edge
    push = np.array([-along[1], along[0]])  # the opening direction
    for a, b in ((hinge - 0.8 * along, hinge), (hinge + width * along, hinge + (width + 0.8) * along)):
        ax.plot([a[0], b[0]], [a[1], b[1]], color="0.35", lw=3, solid_capstyle="butt")
    ax.plot(*zip(hinge, hinge + width * along), color="0.6", lw=1.5, ls=":")
    angle = float(log["door"][:, 0].max())
    edge = hinge + width * (np.cos(angle) * along + np.sin(angle) * push)
    ax.plot(*zip(hinge, edge), color="saddlebrown", lw=2.5, label=f"door at {np.degrees(angle):.0f} deg")


def figures(results, out, cfg):
    plt = common.figure_module()
    first = {r["name"]: r["log"] for r in results if r["trial"] == 0}
    log = first["scenario1"]
    t = log["t"][:, 0]
    size = float(log["obstacle_size"][0])
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    for i, axis in enumerate("xy"):
        line, = axes[0].plot(t, log["base"][:, i], label=f"MB {axis} (simulated)")
        axes[0].plot(t, log["base_ref"][:, i], "--", color=line.get_color(), label=f"MB {axis} reference")
    shade_phases(axes[0], log)
    axes[0].set(xlabel="time [s]", ylabel="base position [m]")
    axes[0].set_title("Scenario 1: mobile base over time", pad=16)
    axes[0].legend(handles=axes[0].get_legend_handles_labels()[0] + phase_legend_handles(), fontsize=8,
                   loc="upper left")
    plot_paths(axes[1], log, size, cfg)
    draw_door(axes[1], log)
    axes[1].legend(fontsize=8, loc="lower right")
    axes[1].set_title("Scenario 1: planned and actual base path (to scale)")
    fig.tight_layout()
    fig.savefig(out / "fig13_door_base.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    for i, axis in enumerate("xyz"):
        axes[0].plot(t, log["true"][:, i], label=f"$f_{axis}$ (true)")
        axes[1].plot(t, log["true"][:, 3 + i], label=fr"$\tau_{axis}$ (true)")
        axes[2].plot(t, 1e3 * (log["ee"][:, i] - log["ee_ref"][:, i]), label=f"{axis}")
    axes[0].plot(t, np.linalg.norm(log["estimated"][:, :3], axis=1), "k", alpha=0.5, label="|f| estimated")
    axes[0].set(ylabel="EE force [N]")
    axes[1].set(ylabel="EE torque [N m]")
    axes[2].set(ylabel="EE - reference [mm]")
    axes[3].plot(t, np.degrees(log["door"][:, 0]), "k", label="door")
    axes[3].plot(t, np.degrees(log["lever"][:, 0]), "k--", label="lever")
    axes[3].set(ylabel="angle [deg]", xlabel="time [s]")
    for ax in axes:
        shade_phases(ax, log, labels=ax is axes[0])
        ax.legend(loc="upper left", fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle("Scenario 1: interaction at the end effector during phases A-E", y=0.995)
    fig.tight_layout()
    fig.savefig(out / "fig14_door_ee.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    for name in ("scenario1", "scenario2", "scenario3"):
        plot_paths(ax, first[name], size, cfg, label=name)
    draw_door(ax, first["scenario1"])
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("Base paths of the three scenarios (obstacles and chassis to scale)")
    fig.tight_layout()
    fig.savefig(out / "fig15_door_scenarios.png", dpi=110)
    plt.close(fig)


def plot_paths(ax, log, size, cfg, label=None):
    """Planned (waypoints, dashed) and actual base path, the true box filled and the robot's map of it
    outlined, and the chassis at the start and the end, all in metres and to scale."""
    suffix = f" ({label})" if label else ""
    line, = ax.plot(log["base"][:, 0], log["base"][:, 1], label=f"actual{suffix}")
    colour = line.get_color()
    ax.plot(log["planned_path"][:, 0], log["planned_path"][:, 1], "--o", ms=3, color=colour,
            label=f"planned{suffix}")
    draw_box(ax, log["obstacle_true"], size, color=colour, alpha=0.35, label=f"box{suffix}")
    draw_box(ax, log["obstacle_mapped"], size, fill=False, ec=colour, ls=":", lw=1.2)
    draw_footprint(ax, log["base"][0], ec=colour, lw=0.8, alpha=0.6)
    draw_footprint(ax, log["base"][-1], ec=colour, lw=1.2)
    ax.set(xlabel="x [m]", ylabel="y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)


def successes(block):
    """'4/4', or '4/4 (1 regrasped)' when trials needed a second closing of the gripper."""
    text = f"{block['successes']}/{block['trials']}"
    return text + (f" ({block['regrasped']} regrasped)" if block.get("regrasped") else "")


def table(summary):
    lines = ["| metric | " + " | ".join(n for n, _, _ in SCENARIOS) + " |", "|---|" + "---|" * len(SCENARIOS)]
    lines.append("| successes | " + " | ".join(successes(summary[n]) for n, _, _ in SCENARIOS) + " |")
    for key, digits in (("peak_mb_error_mm", 2), ("rms_mb_error_mm", 2), ("peak_ee_force_n", 1),
                        ("peak_ee_torque_nm", 2), ("peak_ee_force_estimated_n", 1), ("peak_ee_torque_estimated_nm", 2),
                        ("min_obstacle_clearance_m", 3), ("door_angle_rad", 3),
                        ("min_arm_sigma_de", 3),
                        ("oscillation_force_pp_n", 2), ("oscillation_torque_pp_nm", 3),
                        *((key, 2) for key in PUSH_METRICS + HINGE_METRICS + REPLAN_METRICS)):
        cells = []
        for name, _, _ in SCENARIOS:
            cell = common.fmt(summary[name][key], digits)
            if name in PAPER and key in PAPER[name]:
                cell += f" (paper {common.fmt(PAPER[name][key], digits)})"
            cells.append(cell)
        lines.append(f"| {key} | " + " | ".join(cells) + " |")
    lines.append(f"\nfixed / variable peak force (scenario 1): {summary['fixed_to_variable_peak_force_ratio']:.2f}; "
                 "paper bounds: peak force < 30 N, torque < 0.6 N m, D-E oscillation < 5 N and < 0.2 N m")
    lines.append("correlation over the trials of the least arm sigma_min in D-E with the peak D-E torque: "
                 f"{summary['peak_torque_arm_sigma_correlation']:.2f}")
    return f"Table 5 ({summary['trials_per_scenario']} trials per scenario, mean ± std)\n\n" + "\n".join(lines)


def sweep_summary(summaries):
    """Statistics over single trials of door runs at several seeds ({seed: door.json content}): per law,
    the successes and the D-E peaks of every trial, how many stay within the paper's torque bound (true
    and as the estimate reads it), and the per-seed spread of the scenario means and of the fixed /
    variable force ratio."""
    blocks_of_law = {}
    for summary in summaries.values():
        for name, _, law in SCENARIOS:
            blocks_of_law.setdefault(law, []).append(summary[name])
    result = {"seeds": sorted(summaries), "paper_peak_torque_nm": PAPER_PEAK_TORQUE_NM}
    for law, blocks in blocks_of_law.items():
        rows = [row for block in blocks for row in block["per_trial"]]
        torque, estimated, force = (np.array([r[key] for r in rows], dtype=float) for key in
                                    ("peak_ee_torque_nm", "peak_ee_torque_estimated_nm", "peak_ee_force_n"))
        reached = np.isfinite(torque)  # a trial that never reached D has no D-E peak
        result[law] = {
            "trials": len(rows), "successes": int(sum(r["success"] for r in rows)),
            "trials_reaching_d": int(reached.sum()),
            "peak_ee_torque_nm": _spread(torque[reached]),
            "trials_within_torque_bound": int((torque[reached] <= PAPER_PEAK_TORQUE_NM).sum()),
            "peak_ee_torque_estimated_nm": _spread(estimated[reached]),
            "trials_within_torque_bound_estimated": int((estimated[reached] <= PAPER_PEAK_TORQUE_NM).sum()),
            "peak_ee_force_n": _spread(force[reached]),
            "scenario_mean_peak_ee_torque_nm": _range(b["peak_ee_torque_nm"][0] for b in blocks),
            "scenario_mean_peak_ee_torque_estimated_nm":
                _range(b["peak_ee_torque_estimated_nm"][0] for b in blocks),
        }
    ratios = np.array([s["fixed_to_variable_peak_force_ratio"] for s in summaries.values()], dtype=float)
    result["fixed_to_variable_peak_force_ratio"] = _spread(ratios)
    return result


def _range(values):
    """[least, largest] of the finite values."""
    values = np.asarray(list(values), dtype=float)
    return [float(np.nanmin(values)), float(np.nanmax(values))]


def _spread(values):
    """{mean, min, max} of an array (nan when empty)."""
    if values.size == 0:
        return {"mean": float("nan"), "min": float("nan"), "max": float("nan")}
    return {"mean": float(values.mean()), "min": float(values.min()), "max": float(values.max())}


def sweep_table(sweep):
    bound = sweep["paper_peak_torque_nm"]
    seeds = sweep["seeds"]
    contiguous = seeds == list(range(seeds[0], seeds[-1] + 1))
    listed = f"{seeds[0]}-{seeds[-1]}" if contiguous and len(seeds) > 1 else ", ".join(map(str, seeds))
    lines = [f"Door runs over {len(seeds)} seeds ({listed}), single trials",
             "", "| law | successes | peak D-E torque [N m] mean (min-max) | at or below "
             f"{bound} N m | as the estimate reads it: mean (at or below; per scenario and seed) | "
             "true, per scenario and seed | peak D-E force [N] |",
             "|---|---|---|---|---|---|---|"]
    for law in ("variable", "fixed"):
        if law not in sweep:
            continue
        b = sweep[law]
        t, e, f = b["peak_ee_torque_nm"], b["peak_ee_torque_estimated_nm"], b["peak_ee_force_n"]
        lo, hi = b["scenario_mean_peak_ee_torque_nm"]
        elo, ehi = b["scenario_mean_peak_ee_torque_estimated_nm"]
        lines.append(f"| {law} | {b['successes']}/{b['trials']} | {t['mean']:.2f} ({t['min']:.2f}-{t['max']:.2f}) | "
                     f"{b['trials_within_torque_bound']} of {b['trials_reaching_d']} | {e['mean']:.2f} "
                     f"({b['trials_within_torque_bound_estimated']} at or below; {elo:.2f}-{ehi:.2f}) | "
                     f"{lo:.2f}-{hi:.2f} | {f['mean']:.1f} |")
    r = sweep["fixed_to_variable_peak_force_ratio"]
    lines.append(f"\nfixed / variable peak force (scenario 1) per seed: {r['min']:.2f}-{r['max']:.2f}, "
                 f"{r['mean']:.2f} on average")
    return "\n".join(lines)

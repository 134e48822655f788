"""Shared pieces of the experiments: configuration, per-trial seeds, the executor map with a progress
bar, statistics, the WMM model of the simulated robot, minimum-jerk profiles and log writing."""

import concurrent.futures
import copy
import json
import os
import pathlib
import tomllib

import numpy as np

import vamm

from .config import CONFIG


def load_config(override=None):
    """The parameters of config.py, with the sections and names of a TOML file `override` replacing them."""
    config = copy.deepcopy(CONFIG)
    if override:
        with open(override, "rb") as file:
            for section, values in tomllib.load(file).items():
                if section not in config:
                    raise ValueError(f"{override}: unknown section [{section}]")
                for key, value in values.items():
                    if key not in config[section]:
                        raise ValueError(f"{override}: unknown parameter {section}.{key}")
                    config[section][key] = value
    return config


def trial_seeds(seed, name, count):
    """Independent seeds per trial from (seed, experiment name): the same whatever runs them."""
    key = [seed] + [ord(c) for c in name]
    return [int(s.generate_state(1, np.uint64)[0]) for s in np.random.SeedSequence(key).spawn(count)]


def run_trials(function, specs, executor=None, jobs=None, progress=True, label="trials"):
    """function(spec) for every spec through a concurrent.futures.Executor (a process pool of `jobs`
    workers if none is given); results in the order of specs, whatever order they finish in."""
    own = executor is None
    if own:
        workers = jobs or min(len(specs), os.cpu_count() or 1)
        executor = (concurrent.futures.ProcessPoolExecutor(max_workers=workers) if workers > 1
                    else _SerialExecutor())
    try:
        futures = {executor.submit(function, spec): i for i, spec in enumerate(specs)}
        results = [None] * len(specs)
        bar = _progress(len(specs), label) if progress else None
        for future in concurrent.futures.as_completed(futures):
            results[futures[future]] = future.result()
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        return results
    finally:
        if own:
            executor.shutdown()


class _SerialExecutor(concurrent.futures.Executor):
    """Runs each submission at once in this process (one job: no pool to start)."""

    def submit(self, fn, *args, **kwargs):
        future = concurrent.futures.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as error:  # noqa: BLE001 - handed to the caller through the future
            future.set_exception(error)
        return future


def _progress(total, label):
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=label, unit="trial", leave=False)


def mean_std(values):
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return [float("nan"), float("nan")]
    return [float(values.mean()), float(values.std(ddof=1)) if values.size > 1 else 0.0]


def minimum_jerk(t, start, duration):
    """(s, s') of the minimum-jerk profile from 0 to 1 over [start, start + duration]."""
    if duration <= 0.0:
        return (1.0 if t >= start else 0.0), 0.0
    u = min(max((t - start) / duration, 0.0), 1.0)
    s = u**3 * (10.0 - 15.0 * u + 6.0 * u * u)
    rate = 30.0 * u * u * (1.0 - u) ** 2 / duration if 0.0 < u < 1.0 else 0.0
    return s, rate


# Quaternions [w, x, y, z] through the library's own bound functions (quaternion.hpp), so that the
# experiments measure with the same algebra the controller uses.
def quat_from_matrix(R):
    return vamm.quat_from_rotation_matrix(np.asarray(R, dtype=float))


def quat_from_axis_angle(axis, angle):
    axis = np.asarray(axis, dtype=float)
    return vamm.quat_exp(axis / np.linalg.norm(axis) * angle)


def quat_mul(a, b):
    return vamm.quat_mul(np.asarray(a, dtype=float), np.asarray(b, dtype=float))


def rotation_vector(q):
    """The rotation vector (axis * angle, short way) of a unit quaternion."""
    return vamm.quat_log(np.asarray(q, dtype=float))


def conjugate(q):
    return vamm.quat_inverse(np.asarray(q, dtype=float))


def wmm_model(sim, config, arm=None):
    """The controller's model of the simulated WMM: its mecanum base, the Gen3 with the scene's tool (or
    the chain `arm`, e.g. the Gen3 with narrowed stops), mounted as wmm.xml states, wheels limited to the
    configured rim speed."""
    import vamm

    g = sim.geometry
    limit = config["common"]["wheel_rim_speed_limit_m_s"] / g.wheel_radius
    return vamm.MobileManipulator(sim.mecanum_base(), arm or vamm.Chain.gen3(g.tool_length),
                                  mount_xyz=np.asarray(g.mount_position), mount_yaw=g.mount_yaw,
                                  wheel_speed_limit=limit)


def start_at_paper_q0(config, seed, scene="hand_guiding"):
    """The scene (a name or a SceneSpec, as vamm.sim.load takes it) reset to the paper's q0, the
    controller's model of it, and the initial EE position, orientation [w, x, y, z] and base position
    (x, y) that the references are built on."""
    import vamm.sim

    sim = vamm.sim.load(scene, seed=seed)
    sim.reset(vamm.sim.Simulation.paper_q0())
    calibrate_sensors(sim, config)
    wmm = wmm_model(sim, config)
    q = sim.measurement.q
    pose0 = wmm.ee_pose(q)
    return sim, wmm, pose0[:3, 3].copy(), quat_from_matrix(pose0[:3, :3]), np.asarray(q[:2]).copy()


def set_grip(sim, section):
    """The grip's holding force of a config section's grip_holding_force_n (N) on the simulation; None
    keeps the grasp file's (grasp.xml: 235 N)."""
    if section["grip_holding_force_n"] is not None:
        sim.grip_holding_force = float(section["grip_holding_force_n"])


def joint_limits(config):
    """The stops as every experiment's controller keeps them ([common] joint_stop_*)."""
    import vamm

    c = config["common"]
    return vamm.JointPositionLimits(deceleration=c["joint_stop_deceleration_rad_s2"],
                                    margin=c["joint_stop_margin_rad"])


def stop_distance_min(q_arm, chain):
    """The least distance (rad) of any of the chain's joints to one of its stops over a log of arm angles
    (one row per sample): how near the run came to where vamm.JointPositionLimits act."""
    q = np.atleast_2d(q_arm)
    return float(np.min(np.minimum(q - np.asarray(chain.lower_limits), np.asarray(chain.upper_limits) - q)))


def calibrate_sensors(sim, config):
    """The joint torque sensors' sensitivity calibration before a trial, if [common]
    calibrate_torque_sensitivity asks for it (vamm.sim.SensitivityCalibrationPlan.gen3(), with [common]
    calibration_swing_cycles swings of joint 1). The simulation ends reset where it started, the
    sensitivity set on its estimator; tares come after it."""
    import vamm.sim

    if config["common"]["calibrate_torque_sensitivity"]:
        plan = vamm.sim.SensitivityCalibrationPlan.gen3()
        plan.swing_cycles = int(config["common"]["calibration_swing_cycles"])
        vamm.sim.calibrate_torque_sensitivity(sim, plan)


class JointTorqueTare:
    """The joint-space tare of the wrench estimate before contact, as a robot zeroes its force sensing:
    the mean residual tau_model - tau_sensor / k (Measurement.torque_residual; k the sensors' calibrated
    sensitivity, 1 uncalibrated) over the window [start, end) s, at rest with nothing touching the tool,
    becomes the estimator's torque offset (Simulation.set_torque_offset) at `end`."""

    def __init__(self, window):
        self.start, self.end = window
        self.total, self.count, self.offset = np.zeros(7), 0, None

    @property
    def done(self):
        return self.offset is not None

    def update(self, sim, measurement, t):
        """Collects the residual inside the window and sets the offset at its end; True once set. The
        measurement at hand was taken before it: the estimate carries the tare from the next one on."""
        if self.done:
            return True
        if t >= self.end:
            self.offset = self.total / max(self.count, 1)
            if sim.set_torque_offset(self.offset) != vamm.Status.OK:
                raise RuntimeError("tare: the mean residual is not finite")
            return True
        if t >= self.start:
            self.total += np.asarray(measurement.torque_residual)
            self.count += 1
        return False


def write_json(path, data):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2, default=_plain) + "\n")


def _plain(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not serializable: {type(value)}")


def save_log(directory, name, log):
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(directory / f"{name}.npz", **{k: np.asarray(v) for k, v in log.items()})


def figure_module():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def fmt(pair, digits=2):
    m, s = pair
    return f"{m:.{digits}f} ± {s:.{digits}f}"

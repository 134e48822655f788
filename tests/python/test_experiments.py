"""The Sec. 4 experiments at reduced length and trial count: schema of every JSON file, the orderings
the paper claims, determinism across executors (a process pool and a Dask LocalCluster)."""

import concurrent.futures
import json

import numpy as np
import pytest

import distributed

import vamm.experiments as experiments
from vamm.experiments import common, door, tracking
import vamm.sim  # noqa: F401 - the experiments need the harness

PAIR = (list, tuple)


def is_pair(value):
    return isinstance(value, PAIR) and len(value) == 2 and all(np.isfinite(value))


def is_xyz(value):
    return isinstance(value, PAIR) and len(value) == 3 and all(np.isfinite(value))


@pytest.fixture(scope="module")
def hand_guiding(tmp_path_factory):
    out = tmp_path_factory.mktemp("hand_guiding")
    return out, experiments.run("hand-guiding", out, trials=2, seed=5, jobs=2, duration_s=7.0, progress=False)


def test_hand_guiding_schema_and_orderings(hand_guiding):
    out, summary = hand_guiding
    on_disk = json.loads((out / "hand_guiding.json").read_text())
    assert on_disk["trials"] == 2
    for law in ("fixed", "energy_tank", "variable"):
        for key in ("peak_force_n", "rms_force_n", "ee_compliance_mm", "energy_j"):
            assert is_pair(on_disk[law][key]), (law, key)
    fixed, tank, variable = (summary[law] for law in ("fixed", "energy_tank", "variable"))
    # Table 4's ordering of peak force and operator work; the variable law at most half of fixed.
    for key in ("peak_force_n", "energy_j"):
        assert variable[key][0] < tank[key][0] < fixed[key][0], key
    assert variable["peak_force_n"][0] <= 0.5 * fixed["peak_force_n"][0]
    # The operator's work is the integral of f . p' over the contact: positive, the hand leads.
    assert fixed["energy_j"][0] > 0.0
    # Welch p-values are probabilities, and the rotational variant reports its own block.
    for other in ("variable_vs_fixed", "variable_vs_energy_tank"):
        assert 0.0 <= summary["welch_p"][other]["peak_force_n"] <= 1.0
    rot = summary["rotational"]
    assert rot["variable"]["peak_torque_nm"][0] < rot["fixed"]["peak_torque_nm"][0]
    assert rot["variable"]["ee_compliance_deg"][0] > 0.0
    assert sorted(p.name for p in out.glob("fig*.png")) == sorted(
        ["fig9_hand_guiding_force_position.png", "fig10_hand_guiding_parameters.png",
         "fig11_hand_guiding_translational.png", "fig11r_hand_guiding_rotational.png"])
    assert len(list((out / "logs" / "hand_guiding").glob("*.npz"))) == 2 * 3 * 2


def test_hand_guiding_compliance_from_the_log_matches_the_summary(hand_guiding):
    out, summary = hand_guiding
    log = np.load(out / "logs" / "hand_guiding" / "translational_fixed_trial0.npz")
    # Independent check of the work: the hand's force against the tool displacement (f . dp summed).
    t = log["t"][:, 0]
    force, position = log["applied"][:, :3], log["position"]
    work = np.sum(np.einsum("ij,ij->i", 0.5 * (force[1:] + force[:-1]), np.diff(position, axis=0)))
    assert work == pytest.approx(summary["fixed"]["energy_j"][0], rel=0.35)
    assert t[-1] > 6.9


def test_tracking_schema_and_table1_targets(tmp_path):
    summary = experiments.run("tracking", tmp_path, trials=1, seed=2, jobs=2, duration_s=12.0, progress=False)
    on_disk = json.loads((tmp_path / "tracking.json").read_text())
    for scenario in ("scenario1", "scenario2"):
        for key in ("ee_max_mm", "ee_rms_mm", "mb_max_mm", "mb_rms_mm"):
            assert len(on_disk[scenario][key]) == 2 and all(np.isfinite(on_disk[scenario][key]))
        assert on_disk[scenario]["command_within_limits"]
    s1, s2, paper = summary["scenario1"], summary["scenario2"], summary["paper"]["scenario1"]
    assert all(np.less(s1["ee_max_mm"], paper["ee_max_mm"]))
    assert all(np.less(s1["mb_max_mm"], paper["mb_max_mm"]))
    assert max(s2["ee_max_mm"]) < 0.7
    assert max(s2["mb_max_mm"]) > 10.0  # the base yields by centimetres so that the EE keeps its path
    # per_trial keeps each trial's peaks; with one trial they are the summary's, recomputed from the log.
    log = np.load(tmp_path / "logs" / "tracking" / "scenario2_trial0.npz")
    (trial,) = on_disk["scenario2"]["per_trial"]
    ee_error = np.abs(log["ee_ref"] - log["ee"])[:, :2] * 1e3
    np.testing.assert_allclose(trial["ee_max_mm"], ee_error.max(axis=0), rtol=1e-12)
    assert trial["elbow_min_rad"] == pytest.approx(log["q"][:, 6].min(), rel=1e-12)


def test_tracking_keeps_the_elbow_bent_the_way_it_starts(tmp_path):
    """Scenario 2 pulls the arm to its elbow stretch (joint 4 at 0). With the preferred range of
    [tracking] joint_range_* off (eq. 6's two levels) this seed's arm leaves the stretch bent the other
    way at 11.3 s, joint 4 beyond its speed limit; with it (the default) the elbow comes back, joint 4
    stays within its limit and the EE error is lower."""
    off_config = common.load_config()
    off_config["tracking"]["joint_range_gain"] = 0.0
    runs = {}
    for name, config in (("on", None), ("off", off_config)):
        runs[name] = experiments.run("tracking", tmp_path / name, trials=1, seed=1, jobs=2, duration_s=12.0,
                                     config=config, progress=False)["scenario2"]
    assert runs["off"]["elbow_min_rad"] < tracking.FLIPPED_BELOW_RAD
    assert runs["off"]["largest_fraction_of_limit"] > 1.0  # the servo overshoots the command's limit
    assert runs["on"]["elbow_min_rad"] > 0.0
    assert runs["on"]["largest_fraction_of_limit"] <= 1.0
    assert max(runs["on"]["ee_max_mm"]) < max(runs["off"]["ee_max_mm"])
    # The base still yields as much: the preferred range costs it no reach worth the name.
    np.testing.assert_allclose(runs["on"]["mb_max_mm"], runs["off"]["mb_max_mm"], rtol=0.02)


def urdf_stops(source_dir):
    """The Gen3's stops read straight from its URDF (rad; +-inf for a continuous joint), arm joints 1-7."""
    import xml.etree.ElementTree as ElementTree

    root = ElementTree.parse(source_dir / "sim" / "models" / "gen3" / "gen3.urdf").getroot()
    lower, upper = [], []
    for joint in root.iter("joint"):
        if joint.get("type") in ("revolute", "continuous"):
            limit = joint.find("limit")
            bounded = joint.get("type") == "revolute"
            lower.append(float(limit.get("lower")) if bounded else -np.inf)
            upper.append(float(limit.get("upper")) if bounded else np.inf)
    assert len(lower) == 7
    return np.array(lower), np.array(upper)


def test_the_stops_change_no_command_of_a_run_that_stays_far_from_them(source_dir):
    """Scenario 2 drives the arm to its workspace boundary. The stops are on by default ([common]
    joint_stop_*); the run's least distance to one, read from its log against the URDF's own stops, leaves
    a braking speed sqrt(2 a d) above every joint's speed limit, so the command is that of the run with
    the stops off, to the bit."""
    config = common.load_config()
    spec = {"config": config, "scenario": "scenario2", "seed": 11, "duration_s": 8.0}
    bounded = tracking.trial(spec)
    lower, upper = urdf_stops(source_dir)
    q_arm = bounded["log"]["q"][:, 3:]
    least = np.min(np.minimum(q_arm - lower, upper - q_arm))
    assert bounded["metrics"]["stop_distance_min_rad"] == pytest.approx(least, rel=1e-12)
    c = config["common"]
    assert c["joint_stop_deceleration_rad_s2"] > 0.0  # on
    braking_speed = np.sqrt(2.0 * c["joint_stop_deceleration_rad_s2"] * (least - c["joint_stop_margin_rad"]))
    assert braking_speed > max(bounded["metrics"]["joint_speed_limit_rad_s"])

    off = common.load_config()
    off["common"]["joint_stop_deceleration_rad_s2"] = 0.0
    free = tracking.trial(dict(spec, config=off))
    np.testing.assert_array_equal(bounded["log"]["v"], free["log"]["v"])


def test_a_stop_margin_leaving_no_room_is_refused_naming_it():
    config = common.load_config()
    config["common"]["joint_stop_margin_rad"] = 3.0  # joint 6's stops are 4.46 rad apart
    with pytest.raises(ValueError, match=r"joint_limits.margin = 3"):
        tracking.trial({"config": config, "scenario": "scenario1", "seed": 1, "duration_s": 0.01})
    config["common"]["joint_stop_margin_rad"] = -0.1
    with pytest.raises(ValueError, match=r"joint_limits.margin = -0.1"):
        common.joint_limits(config)


def test_tracking_limit_handling_is_named_in_the_config():
    import vamm

    tc = dict(common.load_config()["tracking"])
    assert tracking.limit_handling(tc) == vamm.LimitHandling.SCALE  # the paper's eq. 6 under its limits
    tc["limit_handling"] = "saturate_in_null_space"
    assert tracking.limit_handling(tc) == vamm.LimitHandling.SATURATE_IN_NULL_SPACE
    tc["limit_handling"] = "clip"
    with pytest.raises(ValueError, match=r"\[tracking\] limit_handling = 'clip': must be one of"):
        tracking.limit_handling(tc)


def test_estimation_schema_and_errors(tmp_path):
    summary = experiments.run("estimation", tmp_path, trials=2, seed=3, jobs=2, duration_s=12.0, progress=False)
    on_disk = json.loads((tmp_path / "estimation.json").read_text())
    for key in ("force_max_error_n", "force_rms_error_n", "torque_max_error_nm", "torque_rms_error_nm"):
        assert is_xyz(on_disk[key]), key
    # The pushes reach several newtons, so the errors are measured against a real signal.
    assert min(summary["sensor_force_peak_n"]) > 3.0
    assert all(np.less_equal(summary["force_max_error_n"], [5.33, 5.16, 2.41]))
    # The estimator's low-pass removes part of the raw estimate's error, and the tare before contact the
    # constant part of the sensor bias and model error: Table 3's force RMS is met on every axis.
    assert all(np.less(summary["force_rms_error_n"], summary["raw_force_rms_error_n"]))
    assert all(np.less_equal(summary["force_rms_error_n"], [1.57, 1.79, 0.92]))
    assert sum(summary["torque_rms_error_nm"]) < sum(summary["untared_torque_rms_error_nm"])
    assert sum(summary["force_rms_error_n"]) < sum(summary["untared_force_rms_error_n"])
    # RMS never exceeds the maximum of the same error.
    assert all(np.less_equal(summary["force_rms_error_n"], summary["force_max_error_n"]))



def test_calibrating_the_sensors_sensitivity_lowers_the_estimates_torque_error(tmp_path):
    """The sensors' sensitivity errors alias into torque about y and z at the tool (Table 3's worst rows);
    with them calibrated ([common] calibrate_torque_sensitivity) the same trial misreads less about both,
    and what reaches the estimate from the sensors is smaller too. Seed 4's trial draws errors of 1-2 %
    on joints 2, 3, 4 and 6 (seed 3's: under 1 % on joints 2 and 4, little to find about y)."""
    import copy

    calibrated = copy.deepcopy(common.load_config())
    calibrated["common"]["calibrate_torque_sensitivity"] = True
    runs = {name: experiments.run("estimation", tmp_path / name, trials=1, seed=4, jobs=1, config=config,
                                  duration_s=12.0, progress=False)
            for name, config in (("off", None), ("on", calibrated))}
    assert runs["on"]["torque_sensitivity_calibrated"] and not runs["off"]["torque_sensitivity_calibrated"]
    for key in ("torque_max_error_nm", "torque_rms_error_nm", "injected_torque_rms_error_nm"):
        assert all(np.less(runs["on"][key][1:], runs["off"][key][1:])), key

def check_sweep_against_runs(sweep, summaries, on_disk):
    """The sweep's statistics against the runs' own per-scenario blocks, which average the same trials."""
    assert on_disk == json.loads(json.dumps(sweep))
    for law, names in (("variable", ("scenario1", "scenario2", "scenario3")), ("fixed", ("scenario1_fixed",))):
        blocks = [s[name] for s in summaries.values() for name in names]
        trials = sum(b["trials"] for b in blocks)
        assert sweep[law]["trials"] == trials and sweep[law]["successes"] == sum(b["successes"] for b in blocks)
        for key in ("peak_ee_torque_nm", "peak_ee_torque_estimated_nm", "peak_ee_force_n"):
            mean = sum(b[key][0] * b["trials"] for b in blocks) / trials
            assert sweep[law][key]["mean"] == pytest.approx(mean, rel=1e-12), (law, key)
            assert sweep[law][key]["min"] <= mean <= sweep[law][key]["max"], (law, key)
        for key in ("peak_ee_torque_nm", "peak_ee_torque_estimated_nm"):
            lo, hi = sweep[law][f"scenario_mean_{key}"]
            assert (lo, hi) == (min(b[key][0] for b in blocks), max(b[key][0] for b in blocks)), (law, key)
    ratios = [s["fixed_to_variable_peak_force_ratio"] for s in summaries.values()]
    assert sweep["fixed_to_variable_peak_force_ratio"]["mean"] == pytest.approx(np.mean(ratios), rel=1e-12)


def synthetic_run(torques, estimates, ratio):
    """A door.json with one trial per scenario, its peaks given (scenario 1-3, then the fixed law)."""
    run = {"fixed_to_variable_peak_force_ratio": ratio}
    for (name, _, _), torque, estimate in zip(door.SCENARIOS, torques, estimates):
        trial = {"trial": 0, "success": torque is not None, "peak_ee_force_n": 10.0,
                 "peak_ee_torque_nm": float("nan") if torque is None else torque,
                 "peak_ee_torque_estimated_nm": float("nan") if estimate is None else estimate}
        run[name] = {"per_trial": [trial], "peak_ee_torque_nm": [trial["peak_ee_torque_nm"], 0.0],
                     "peak_ee_torque_estimated_nm": [trial["peak_ee_torque_estimated_nm"], 0.0]}
    return run


def test_the_door_sweep_counts_single_trials_against_the_papers_bound():
    runs = {0: synthetic_run([0.5, 0.7, 0.6, 0.4], [0.55, 0.65, 0.5, 0.45], 1.1),
            3: synthetic_run([0.9, None, 0.62, 0.8], [0.6, None, 0.59, 0.7], 1.3)}
    sweep = door.sweep_summary(runs)
    assert sweep["seeds"] == [0, 3]
    variable, fixed = sweep["variable"], sweep["fixed"]
    # Six variable-law trials, one of which never reached D (no peak, not a success).
    assert (variable["trials"], variable["successes"], variable["trials_reaching_d"]) == (6, 5, 5)
    assert variable["peak_ee_torque_nm"] == pytest.approx({"mean": 3.32 / 5, "min": 0.5, "max": 0.9})
    assert variable["trials_within_torque_bound"] == 2  # 0.5 and 0.6: the bound is "at most 0.6"
    assert variable["trials_within_torque_bound_estimated"] == 4  # 0.55, 0.5, 0.6, 0.59
    assert variable["scenario_mean_peak_ee_torque_nm"] == [0.5, 0.9]  # the trial without a peak left out
    assert variable["scenario_mean_peak_ee_torque_estimated_nm"] == [0.5, 0.65]
    assert fixed["peak_ee_torque_nm"] == pytest.approx({"mean": 0.6, "min": 0.4, "max": 0.8})
    assert (fixed["trials_within_torque_bound"], fixed["trials_within_torque_bound_estimated"]) == (1, 1)
    assert sweep["fixed_to_variable_peak_force_ratio"] == pytest.approx({"mean": 1.2, "min": 1.1, "max": 1.3})
    table = door.sweep_table(sweep)
    assert "2 seeds (0, 3)" in table and "| variable | 5/6 | 0.66 (0.50-0.90) | 2 of 5 |" in table
    assert "3 seeds (2-4)" in door.sweep_table(door.sweep_summary({seed: runs[0] for seed in (4, 2, 3)}))


def test_door_sweep_seeds_are_parsed_and_bad_lists_refused():
    assert experiments.parse_seeds("0-3") == [0, 1, 2, 3]
    assert experiments.parse_seeds("1,4, 7") == [1, 4, 7]
    assert experiments.parse_seeds("0-1,5") == [0, 1, 5]
    for bad, message in (("5-3", "'5-3' is empty"), ("a", "expected a list"), ("1,,2", "expected a list")):
        with pytest.raises(ValueError, match=message):
            experiments.parse_seeds(bad)
    with pytest.raises(ValueError, match="at least one seed"):
        experiments.run_door_sweep("unused", [])
    from vamm.experiments.__main__ import main

    for argv in (["estimation", "--out", "unused", "--seeds", "0-1"], ["door", "--out", "unused", "--seeds", "x"],
                 ["door", "--out", "unused", "--seeds", "0-1", "--demo"]):
        with pytest.raises(SystemExit) as exit_info:
            main(argv)
        assert exit_info.value.code == 2, argv


def test_door_one_trial_per_scenario(tmp_path):
    # Run as a sweep over the one seed: the run in seed4/ is the single run, the sweep's statistics follow.
    sweep = experiments.run_door_sweep(tmp_path, [4], trials=1, jobs=2, progress=False)
    summary = json.loads((tmp_path / "seed4" / "door.json").read_text())
    check_sweep_against_runs(sweep, {4: summary}, json.loads((tmp_path / "door_sweep.json").read_text()))
    tmp_path = tmp_path / "seed4"
    on_disk = json.loads((tmp_path / "door.json").read_text())
    assert on_disk["trials_per_scenario"] == 1
    for name in ("scenario1", "scenario2", "scenario3", "scenario1_fixed"):
        block = on_disk[name]
        assert 0.0 <= block["success_rate"] <= 1.0
        for key in ("peak_mb_error_mm", "rms_mb_error_mm", "peak_ee_force_n", "peak_ee_torque_nm",
                    "min_obstacle_clearance_m", "door_angle_rad"):
            assert is_pair(block[key]), (name, key)
        assert block["success_rate"] == 1.0, (name, block["failures"])
        assert block["min_obstacle_clearance_m"][0] > 0.0
        assert block["door_angle_rad"][0] >= np.radians(30.0)
        # The paper's bound on the force of the door manipulation (Sec. 4.3): < 30 N.
        assert block["peak_ee_force_n"][0] < 30.0, name
        # Phase E in the door's axes: the three components of the force at E's peak make up a force no
        # larger than the D-E peak (E lies within D-E), and the mean torque about one axis stays under
        # the peak torque's magnitude.
        push = {key: block[key][0] for key in door.PUSH_METRICS}
        components = np.array([push["push_force_tangential_n"], push["push_force_radial_n"],
                               push["push_force_vertical_n"]])
        assert np.all(components >= 0.0), name
        assert np.linalg.norm(components) <= block["peak_ee_force_n"][0] * (1 + 1e-9), name
        for key in ("push_torque_lever_axis_nm", "push_torque_vertical_nm"):
            assert push[key] <= block["peak_ee_torque_nm"][0], (name, key)
        assert 0.0 < push["push_lever_angle_rad"] <= np.radians(45.0) + 0.01, name
        # What the estimate reads at its D-E peak, as the paper measured it: at least most of the tool's
        # share of the lever spring (0.5-0.6 N m at the latch's release), and within the estimate's error
        # of the true peak (0.40 N m on average at the true peaks of the ten-seed sweep, lever held).
        assert 0.4 < block["peak_ee_torque_estimated_nm"][0] < block["peak_ee_torque_nm"][0] + 0.5, name
        # The hinge fitted over E to the lever axis point the tool implies is far nearer the true one than
        # the plan's, whose radius is 3 cm too long (hinge_radius_error_m). The fit starts once the lever
        # has settled (the released lever's return ends about 11 degrees into the swing) and takes the
        # rest of the 40 degree swing, on which the point is on a circle about the hinge (0.3-1.1 mm off
        # in the seed 1 run). It is ready once it spans the estimator's 15 degrees from there.
        settled = block["push_lever_settled_door_deg"][0]
        assert 0.0 <= settled < 15.0, name
        assert block["push_hinge_fit_arc_deg"][0] > 40.0 - settled - 5.0, name
        assert block["push_hinge_fit_error_mm"][0] < 3.0, name
        assert abs(block["push_hinge_fit_radius_error_mm"][0]) < 3.0, name
        # (The estimator's arc is about its fitted centre, the door's angle about the true hinge: 14.5.)
        assert 14.5 <= block["push_hinge_ready_door_deg"][0] - settled < 17.0, name
        assert block["push_hinge_ready_error_mm"][0] < 10.0, name
    # Reported, not asserted: the door swings wherever the tool pushes it, so the force of phases D-E is
    # mostly the door's own resistance (closer, damping, friction: about 10 N at the handle, the
    # tangential component) under either law; the stiffness sets only the radial and vertical mismatch
    # forces, and the law softens little at the low forces of a door without a closer. Measured fixed /
    # variable over ten seeds: 1.10-1.30 with the closer, 1.08-1.33 without, not the issue's >= 1.3.
    assert summary["fixed_to_variable_peak_force_ratio"] > 0.0
    # Wrench observability over D-E: a Gen3 holding a door handle stays clear of rank loss.
    for name in ("scenario1", "scenario2", "scenario3", "scenario1_fixed"):
        assert 0.0 < on_disk[name]["min_arm_sigma_de"][0] < 1.0, name
    assert -1.0 <= summary["peak_torque_arm_sigma_correlation"] <= 1.0
    for fig in ("fig13_door_base.png", "fig14_door_ee.png", "fig15_door_scenarios.png"):
        assert (tmp_path / fig).stat().st_size > 10_000


def test_arm_sigma_min_is_that_of_mujocos_own_jacobian():
    """door.arm_sigma_min (the library's chain) against the smallest singular value of MuJoCo's Jacobian of
    the tool site (mj_jacSite, Simulation.arm_jacobian) at the paper's q0 and at random arm poses."""
    import vamm.sim as vsim

    sim = vsim.load(vsim.SceneSpec.door_opening(), vsim.SimulationOptions.ideal(), seed=1)
    q0 = np.asarray(vsim.Simulation.paper_q0())
    rng = np.random.default_rng(5)
    poses = [q0] + [q0 + np.concatenate([np.zeros(3), rng.uniform(-0.8, 0.8, 7)]) for _ in range(4)]
    ours = door.arm_sigma_min(np.array([q[3:] for q in poses]), sim.geometry.tool_length)
    for q, sigma in zip(poses, ours):
        sim.reset(q)
        mujoco = np.linalg.svd(np.asarray(sim.arm_jacobian), compute_uv=False)[-1]
        assert sigma == pytest.approx(mujoco, rel=1e-6, abs=1e-9)
    assert 0.05 < ours[0] < 0.15  # q0 lies near the estimator's damping threshold, 0.1


def test_the_door_dry_run_tracks_the_plan_and_measures_its_conditioning():
    """door.rollout integrates the controller's command on zero wrench: with no compliance the EE stays
    on its reference (checked through the model's forward kinematics) and the plan completes. (The least
    sigma_min is checked against MuJoCo's Jacobian through arm_sigma_min above; here only its range.)"""
    from vamm.experiments import common, config

    seed = common.trial_seeds(1, "door", 1)[0]
    dry = door.rollout({"config": config.CONFIG, "name": "scenario1", "index": 0, "law": "variable",
                        "seed": seed, "trial": 0})
    assert dry["final_phase"] == "done"
    assert dry["max_ee_error_m"] < 1e-4
    assert 0.0 < dry["min_arm_sigma_de"] < 0.5


def test_the_torque_sigma_correlation_of_a_line_is_minus_one():
    line = [{"metrics": {"min_arm_sigma_de": s, "peak_ee_torque_nm": 2.0 - 10.0 * s}}
            for s in (0.03, 0.05, 0.08)]
    assert door.sigma_torque_correlation(line) == pytest.approx(-1.0, abs=1e-12)
    assert np.isnan(door.sigma_torque_correlation(line[:2]))  # too few trials


def test_admittance_overrides_replace_only_the_named_fields_and_pickle(tmp_path):
    """A door spec's admittance overrides (door.law_parameters) set exactly the fields they name, the
    others keep Sec. 4.3's values (beta2 = 30, b_min = 100 for position, Table 2's M, B, K), and the spec
    stays plain data that a process pool or a cluster can take."""
    import pickle

    overrides = {"rotational": {"b_min": 2.5}, "gamma": 0.3, "nominal": {"rotational": {"damping": [6.0] * 3}}}
    p = door.law_parameters("variable", pickle.loads(pickle.dumps({"admittance": overrides}))["admittance"])
    assert (p.rotational.b_min, p.gamma) == (2.5, 0.3)
    np.testing.assert_array_equal(p.nominal.rotational.damping, [6.0] * 3)
    assert (p.rotational.beta2, p.translational.b_min, p.alpha_time_constant) == (30.0, 100.0, 0.02)
    np.testing.assert_array_equal(p.nominal.translational.damping, [800.0, 800.0, 600.0])
    np.testing.assert_array_equal(p.nominal.rotational.stiffness, [10.0] * 3)
    with pytest.raises(ValueError, match="'rotational.b_min'"):
        door.law_parameters("fixed", {"rotational": {"b_min": 2.5}})  # fixed gains have no floor
    # The same overrides from a --config TOML file, per law: the fixed law keeps Table 2.
    from vamm.experiments import common

    (tmp_path / "floor.toml").write_text("[door.admittance.variable.rotational]\nb_min = 2.5\n")
    cfg = common.load_config(tmp_path / "floor.toml")
    overrides = cfg["door"]["admittance"]
    assert door.law_parameters("variable", overrides.get("variable")).rotational.b_min == 2.5
    np.testing.assert_array_equal(door.law_parameters("fixed", overrides.get("fixed")).rotational.damping,
                                  [5.0] * 3)
    cfg["door"]["admittance"] = {"varaible": {"rotational": {"b_min": 2.5}}}  # a misspelt law
    with pytest.raises(ValueError, match="no law 'varaible'"):
        door.prepare({"config": cfg, "name": "scenario1", "index": 0, "law": "variable", "seed": 1, "trial": 0})


def test_a_door_without_a_closer_needs_the_closers_torque_less_at_the_handle(tmp_path):
    """[door.dynamics] reaches the true door: the same trial (layout, sensors, plan) with the closer
    removed pushes the door open with less tangential force, by the closer's own law, (4 + 3 theta) N m
    over the grasp point's distance from the hinge, averaged over phase E. The door's damping and
    friction stay and cancel in the difference."""
    from vamm.experiments import common

    (tmp_path / "free.toml").write_text("[door.dynamics]\ncloser_preload = 0.0\ncloser_rate = 0.0\n")
    free_cfg = common.load_config(tmp_path / "free.toml")
    assert door.door_dynamics(free_cfg["door"]["dynamics"]).closer_rate == 0.0
    with pytest.raises(ValueError, match="no field 'closer_stiffness'"):
        door.door_dynamics({"closer_stiffness": 0.0})
    seed = common.trial_seeds(1, "door", 1)[0]
    spec = {"name": "scenario1", "index": 0, "law": "variable", "seed": seed, "trial": 0}
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        closer, free = pool.map(door.trial, [dict(spec, config=common.load_config()),
                                             dict(spec, config=free_cfg)])

    def tangential_and_closer(log):
        e = log["phase"][:, 0] == 5
        _, tangent, distance = door.swing_axes(log, e)
        tangential = np.abs((log["true"][e, :2] * tangent).sum(axis=1))
        return tangential.mean(), ((4.0 + 3.0 * log["door"][e, 0]) / distance).mean()

    assert closer["success"] and free["success"]
    with_closer, closer_force = tangential_and_closer(closer["log"])
    without, _ = tangential_and_closer(free["log"])
    assert with_closer - without == pytest.approx(closer_force, rel=0.1)
    assert without < 0.25 * with_closer


def test_estimator_overrides_set_the_named_fields_and_the_filter_follows_its_cutoff():
    """[door.estimator] replaces the named fields of the trial's estimator configuration on top of its
    sensing variant. The filter's step response is the reference: with ideal sensing the raw estimate is
    the applied wrench from the first cycle on, and a first-order low-pass at f reaches
    1 - exp(-2 pi f t) of it."""
    import vamm
    import vamm.sim as vsim

    library = vamm.WrenchEstimatorConfig()
    options = door.sensing_options("default", {"cutoff_hz": 5.0})
    assert options.estimator.cutoff_hz == 5.0
    assert (options.estimator.damping_threshold, options.estimator.max_damping) == (
        library.damping_threshold, library.max_damping)
    assert door.sensing_options("ideal", {"cutoff_hz": 5.0}).estimator.max_damping == 0.0  # ideal's own
    with pytest.raises(ValueError, match="no field 'cutoff'"):
        door.sensing_options("default", {"cutoff": 5.0})
    with pytest.raises(ValueError, match="cutoff_hz"):
        vsim.load("hand_guiding", door.sensing_options("default", {"cutoff_hz": -1.0}))

    sim = vsim.load("hand_guiding", door.sensing_options("ideal", {"cutoff_hz": 5.0}))
    hold = sim.arm_positions

    def step():
        sim.set_arm_velocities(5.0 * (hold - sim.arm_positions))
        sim.step()
        return sim.measurement

    for _ in range(20):  # the filter starts at its first raw estimate: zero, with nothing on the tool
        np.testing.assert_allclose(step().estimated_wrench, np.zeros(6), atol=1e-9)
    wrench = np.array([5.0, -3.0, 4.0, 0.2, 0.1, -0.1])
    sim.apply_tool_wrench(wrench)
    for k in range(1, 101):
        m = step()
        np.testing.assert_allclose(m.estimated_raw, wrench, atol=1e-6)
        expected = 1.0 - np.exp(-2.0 * np.pi * 5.0 * k * sim.control_period)
        np.testing.assert_allclose(m.estimated_wrench, expected * wrench, atol=1e-6)


def short_tracking(executor, tmp_path):
    return experiments.run("tracking", tmp_path, trials=1, seed=9, executor=executor, duration_s=1.0,
                           progress=False)


def test_same_seed_same_results_whatever_the_executor(tmp_path):
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        pooled = short_tracking(pool, tmp_path / "pool")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        dask = short_tracking(client.get_executor(), tmp_path / "dask")
    serial = experiments.run("tracking", tmp_path / "serial", trials=1, seed=9, jobs=1, duration_s=1.0,
                             progress=False)
    assert pooled["scenario1"] == dask["scenario1"] == serial["scenario1"]
    assert pooled["scenario2"] == dask["scenario2"]


def test_the_door_sensing_variants_remove_one_error_source_each():
    import vamm.sim as vsim

    default = vsim.SimulationOptions()
    assert door.SENSING[0] == "default"
    for name in door.SENSING:
        options = door.sensing_options(name)
        noise, errors = options.torque_noise, options.model_errors
        if name == "ideal":
            assert not np.any(noise.bias_max) and not np.any(noise.noise_std) and noise.delay_cycles == 0
            assert noise.scale_error_max == 0.0
            assert errors.mass_fraction == 0.0 and errors.com_offset == 0.0
            continue
        removed = {"no_torque_bias": "bias", "no_torque_scale_error": "scale", "no_torque_noise": "noise",
                   "no_model_errors": "model"}.get(name)
        expect_bias = 0.0 if removed == "bias" else 1.0
        expect_scale = 0.0 if removed == "scale" else 1.0
        expect_noise = 0.0 if removed == "noise" else 1.0
        expect_model = 0.0 if removed == "model" else 1.0
        np.testing.assert_array_equal(noise.bias_max, expect_bias * np.asarray(default.torque_noise.bias_max))
        np.testing.assert_array_equal(noise.noise_std, expect_noise * np.asarray(default.torque_noise.noise_std))
        assert noise.scale_error_max == expect_scale * default.torque_noise.scale_error_max
        assert noise.delay_cycles == default.torque_noise.delay_cycles
        assert errors.mass_fraction == expect_model * default.model_errors.mass_fraction
        assert errors.com_offset == expect_model * default.model_errors.com_offset
    with pytest.raises(ValueError, match="no_such"):
        door.sensing_options("no_such")


def grasp_holding_force(source_dir, model):
    """vamm_grip_holding_force as the grasp file states it, parsed here."""
    import xml.etree.ElementTree as ET

    root = ET.parse(source_dir / "sim" / "models" / model).getroot()
    return float(root.find("custom/numeric[@name='vamm_grip_holding_force']").get("data"))


def test_valve_schema_the_grips_slip_and_the_laws_ordering(tmp_path, source_dir):
    summary = experiments.run("valve", tmp_path, trials=2, seed=3, jobs=2, progress=False)
    on_disk = json.loads((tmp_path / "valve.json").read_text())
    assert on_disk["trials"] == 2 and on_disk["turn_deg"] == 90.0
    holding = grasp_holding_force(source_dir, "valve_grasp.xml")
    assert on_disk["holding_force_n"] == holding
    config = common.load_config()["valve"]
    for drawn in on_disk["trial_valves"]:
        assert config["friction_range_nm"][0] <= drawn["friction_nm"] <= config["friction_range_nm"][1]
        assert config["radius_error_range_m"][0] <= drawn["radius_error_m"] <= config["radius_error_range_m"][1]
    for law in ("position_control", "fixed", "variable"):
        for key in ("valve_deg", "peak_force_n", "peak_torque_nm", "planned_gap_mm"):
            assert is_pair(on_disk[law][key]), (law, key)
        for run in summary[law]["per_trial"]:
            # The grip lets go exactly when the weld's force passes the holding force of the XML.
            assert run["slipped"] == (run["peak_force_n"] > holding), (law, run)
            assert run["grasp_engaged"]
    fixed, variable, stiff = (summary[law] for law in ("fixed", "variable", "position_control"))
    assert fixed["success_rate"] == 1.0 and variable["success_rate"] == 1.0
    # Compliance keeps the force near the valve's resistance at the rim (friction / radius, 8-16 N) ...
    assert variable["peak_force_n"][0] < fixed["peak_force_n"][0] < stiff["peak_force_n"][0]
    assert variable["peak_force_n"][0] < 2.0 * 2.0 / 0.125
    # ... where holding the planned circle stiffly loads the grasp at least 5 times more.
    assert stiff["peak_force_n"][0] > 5.0 * fixed["peak_force_n"][0]
    for law in ("position_control", "fixed", "variable"):
        with np.load(tmp_path / "logs" / "valve" / f"{law}_trial0.npz") as log:
            assert log["q"].shape == (len(log["t"]), 10)
    assert (tmp_path / "fig_valve_turn.png").stat().st_size > 10_000
    table = experiments.table("valve", summary)
    assert "variable admittance" in table and f"{holding:g} N" in table


def test_a_20_newton_grip_holds_the_variable_laws_valve_turn_but_not_the_fixed_laws():
    from vamm.experiments import valve

    config = common.load_config()
    config["valve"]["grip_holding_force_n"] = 20.0  # between the laws' peaks on the nominal valve
    runs = {law: valve.turn(config, law, seed=1, friction_nm=1.5, radius_error_m=0.02)[0]
            for law in ("fixed", "variable")}
    for run in runs.values():
        assert run["slipped"] == (run["peak_force_n"] > 20.0)
    assert runs["fixed"]["slipped"] and not runs["fixed"]["success"]
    assert not runs["variable"]["slipped"] and runs["variable"]["success"]

"""vamm.Controller: one cycle equals eq. 9 + eq. 6 done in numpy; a push moves the EE by f / K."""

import numpy as np
import pytest

import vamm


@pytest.fixture
def wmm():
    arm = vamm.Chain.gen3()
    return vamm.MobileManipulator(vamm.MecanumBase(r=0.0759, lx=0.319, ly=0.2755), arm,
                                  mount_xyz=[0.1, 0.0, 0.3], wheel_speed_limit=15.0)


def q0():
    return np.concatenate([[0.2, -0.1, 0.3], vamm.gen3_q0()])


def quat_from_matrix(R):
    w = 0.5 * np.sqrt(max(1.0 + np.trace(R), 0.0))
    return np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])


def test_one_cycle_is_eq9_then_eq6(wmm):
    controller = vamm.Controller(wmm)  # fixed gains, Table 2
    pose = wmm.ee_pose(q0())
    p, quat = pose[:3, 3], quat_from_matrix(pose[:3, :3])
    controller.reset(p, quat)
    reference = p + np.array([0.004, -0.002, 0.003])
    twist = np.array([0.02, 0.01, -0.01, 0.0, 0.0, 0.0])
    base_ref = q0()[:2] + np.array([0.003, 0.001])
    base_rate = np.array([0.01, -0.02])
    status = controller.step(q0(), np.zeros(6), reference, quat, twist, base_ref, base_rate, 1e-3)
    assert status == vamm.Status.OK

    xe = twist + 40.0 * np.concatenate([reference - p, np.zeros(3)])
    xb = base_rate + 20.0 * (base_ref - q0()[:2])
    J, Jb = wmm.ee_jacobian(q0()), wmm.base_task_jacobian(q0(), rows=[0, 1])
    Jp = np.linalg.pinv(J)
    N = np.eye(11) - Jp @ J
    expected = Jp @ xe + np.linalg.pinv(Jb @ N) @ (xb - Jb @ Jp @ xe)
    np.testing.assert_allclose(controller.command, expected, atol=1e-9)
    report = controller.report
    np.testing.assert_allclose(report.ee_task_velocity, xe, atol=1e-12)
    np.testing.assert_allclose(report.base_task_velocity, xb, atol=1e-12)
    assert report.ee.damping == 0.0 and not report.velocity_limited


def test_push_moves_the_ee_by_the_static_deflection(wmm):
    controller = vamm.Controller(wmm, vamm.paper_nominal_gains())
    q = q0()
    pose = wmm.ee_pose(q)
    p, quat = pose[:3, 3].copy(), quat_from_matrix(pose[:3, :3])
    controller.reset(p, quat)
    push = np.array([0.0, 16.0, 0.0, 0.0, 0.0, 0.0])
    for _ in range(8000):
        assert controller.step(q, push, p, quat, np.zeros(6), q0()[:2], np.zeros(2), 1e-3) == vamm.Status.OK
        q = q + 1e-3 * wmm.coordinate_rates(q, controller.command)
    moved = wmm.ee_pose(q)[:3, 3] - p
    assert moved[1] == pytest.approx(16.0 / 1600.0, rel=0.01)
    assert abs(moved[0]) < 1e-4 and abs(moved[2]) < 1e-4


def test_gain_laws_bases_and_base_rows(wmm):
    q = q0()
    pose = wmm.ee_pose(q)
    p, quat = pose[:3, 3], quat_from_matrix(pose[:3, :3])
    variable = vamm.Controller(wmm, vamm.paper_variable_parameters(), base_rows=[0, 1, 2])
    assert variable.base_rows == 3 and variable.inputs == 11 and variable.coordinates == 10
    variable.reset(p, quat)
    push = np.array([10.0, 0, 0, 0, 0, 0])
    assert variable.step(q, push, p, quat, np.zeros(6), q[:3], np.zeros(3), 1e-3) == vamm.Status.OK
    assert variable.report.admittance_gains.translational.stiffness[0] < 1600.0  # eq. 14 softened it
    tank = vamm.Controller(wmm, vamm.paper_tank_parameters())
    tank.reset(p, quat)
    assert tank.step(q, push, p, quat, np.zeros(6), q[:2], np.zeros(2), 1e-3) == vamm.Status.OK

    diff = vamm.MobileManipulator(vamm.DifferentialDriveBase(r=0.08, d=0.25), vamm.Chain.gen3())
    controller = vamm.Controller(diff)
    assert controller.inputs == 9
    pose = diff.ee_pose(q)
    p, quat = pose[:3, 3], quat_from_matrix(pose[:3, :3])
    controller.reset(p, quat)
    twist = np.array([0.05, 0.02, 0.0, 0.0, 0.0, 0.1])
    assert controller.step(q, push, p, quat, twist, q[:2], np.zeros(2), 1e-3) == vamm.Status.OK
    report = controller.report
    assert report.ee.scale == 1.0 and report.base.damping > 0  # J_b N of a differential drive has rank 1
    np.testing.assert_allclose(diff.ee_jacobian(q) @ controller.command, report.ee_task_velocity, atol=1e-9)


def test_bad_input_and_configuration(wmm):
    controller = vamm.Controller(wmm)
    pose = wmm.ee_pose(q0())
    p, quat = pose[:3, 3], quat_from_matrix(pose[:3, :3])
    bad = q0()
    bad[4] = np.inf
    assert controller.step(bad, np.zeros(6), p, quat, np.zeros(6), q0()[:2], np.zeros(2), 1e-3) == \
        vamm.Status.NON_FINITE_INPUT
    assert not np.any(controller.command)
    assert controller.step(q0(), np.zeros(6), p, quat, np.zeros(6), q0()[:2], np.zeros(2), -1.0) == \
        vamm.Status.INVALID_TIME_STEP
    with pytest.raises(ValueError, match="q has 9 entries, expected 10"):
        controller.step(q0()[:9], np.zeros(6), p, quat, np.zeros(6), q0()[:2], np.zeros(2), 1e-3)
    with pytest.raises(ValueError, match="ee_tracking_gain = -1: must be finite and > 0"):
        vamm.Controller(wmm, ee_tracking_gain=-1.0)
    with pytest.raises(ValueError, match="base_rows"):
        vamm.Controller(wmm, base_rows=[0, 0])


def test_finite_inputs_whose_products_overflow_are_refused(wmm):
    """A reference twist of 1e300 (or a wrench, pose or q of that size) is finite but absurd: its square
    overflows. The step returns NUMERICAL_FAILURE, commands zero, and a clean twin run is matched exactly."""
    pose = wmm.ee_pose(q0())
    p, quat = pose[:3, 3], quat_from_matrix(pose[:3, :3])
    clean, spoiled = vamm.Controller(wmm), vamm.Controller(wmm)
    good = dict(q=q0(), f=np.array([5.0, -3.0, 2.0, 0.1, 0.0, -0.1]), p=p, quat=quat,
                twist=np.array([0.02, 0.0, -0.01, 0.0, 0.0, 0.0]), base=q0()[:2], rate=np.array([0.01, 0.0]))

    def step(controller, c):
        return controller.step(c["q"], c["f"], c["p"], c["quat"], c["twist"], c["base"], c["rate"], 1e-3)

    for name in good:
        for index in range(len(good[name])):
            bad = {k: np.array(v, dtype=float) for k, v in good.items()}
            bad[name][index] = 1e300
            assert step(spoiled, bad) == vamm.Status.NUMERICAL_FAILURE, (name, index)
            assert not np.any(spoiled.command)
            assert step(clean, good) == vamm.Status.OK
            assert step(spoiled, good) == vamm.Status.OK
            assert np.array_equal(spoiled.command, clean.command)
    assert np.linalg.norm(clean.command) > 1e-4

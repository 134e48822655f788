"""Bad input through every Python step API: the status comes back the same way as in C++ (a returned
vamm.Status or vamm.PlanStatus, or a result's ``status``), the command is zero, the state untouched,
and a twin that sees one bad input before every good one ends bit for bit where the clean run ends.
The checked mode (vamm.checked) turns a bad status into vamm.checked.VammError, a ValueError."""

import copy
import math

import numpy as np
import pytest

import vamm
from vamm.checked import VammError, call, checked

BAD = [math.nan, math.inf, -math.inf]
BAD_DT = [0.0, -1e-3, math.nan, math.inf, -math.inf]
Q0_POSE_Q = np.r_[0.0, 0.0, 0.0, np.asarray(vamm.gen3_q0())]


def spoiled(arrays, index, value):
    """A copy of the argument list with the index-th scalar (counted across all arrays) set to value."""
    out = [np.array(a, dtype=float, copy=True) for a in arrays]
    for a in out:
        if index < a.size:
            a.flat[index] = value
            return out
        index -= a.size
    raise IndexError(index)


def admittance_inputs(k):
    t = 1e-3 * k
    position = np.array([0.5 + 0.1 * t, -0.02, 0.9])
    half = 0.15 * t
    orientation = np.array([math.cos(half), 0.0, 0.6 * math.sin(half), 0.8 * math.sin(half)])
    twist = np.array([0.1, 0.0, 0.0, 0.0, 0.18, 0.24])
    wrench = np.array([20 * math.cos(3 * t), 15 * math.sin(2 * t), -5, 0.5 * math.sin(t), 0.2, -0.3])
    return [position, orientation, twist, wrench]


ADMITTANCES = [
    (vamm.FixedAdmittance, vamm.paper_nominal_gains),
    (vamm.VariableAdmittance, vamm.paper_variable_parameters),
    (vamm.EnergyTankAdmittance, vamm.paper_tank_parameters),
]


def admittance_state(a):
    return [np.array(a.compliant_position), np.array(a.compliant_orientation), np.array(a.compliant_twist)]


def same(xs, ys):
    return all(np.array_equal(x, y) for x, y in zip(xs, ys, strict=True))


@pytest.mark.parametrize("cls,parameters", ADMITTANCES, ids=lambda x: getattr(x, "__name__", ""))
def test_admittance_step_returns_the_status_and_leaves_no_trace(cls, parameters):
    clean, injected = cls(parameters()), cls(parameters())
    n = 3 + 4 + 6 + 6
    for k in range(2 * (n + len(BAD_DT))):
        good = admittance_inputs(k)
        which = k % (n + len(BAD_DT))
        before = admittance_state(injected)
        if which < n:
            bad = spoiled(good, which, BAD[k % 3])
            assert injected.step(*bad, 1e-3) == vamm.Status.NON_FINITE_INPUT
        else:
            assert injected.step(*good, BAD_DT[which - n]) == vamm.Status.INVALID_TIME_STEP
        assert not np.any(injected.compliant_twist)
        assert same(admittance_state(injected)[:2], before[:2])
        assert clean.step(*good, 1e-3) == vamm.Status.OK
        assert injected.step(*good, 1e-3) == vamm.Status.OK
        assert same(admittance_state(injected), admittance_state(clean))
    # The compared state moved away from the reference (the push made it yield).
    assert np.linalg.norm(clean.compliant_position - admittance_inputs(k)[0]) > 1e-5


def make_wmm():
    return vamm.MobileManipulator(
        vamm.MecanumBase(0.0759, 0.319, 0.2755), vamm.Chain.gen3(), mount_xyz=[0.1, 0.0, 0.3], wheel_speed_limit=20.0
    )


def controller_inputs(k, start_position, start_orientation):
    t = 1e-3 * k
    q = Q0_POSE_Q.copy()
    q[:3] = [0.01 * t, -0.02 * t, 0.05 * t]
    q[3:] += 0.05 * math.sin(t)
    wrench = np.array([10 * math.cos(3 * t), 8 * math.sin(2 * t), -4, 0.4 * math.sin(t), 0.2, -0.3])
    position = start_position + np.array([0.02 * t, 0.0, -0.01 * t])
    twist = np.array([0.02, 0.0, -0.01, 0.0, 0.0, 0.0])
    base = np.array([0.01 * t + 0.005, -0.02 * t])
    base_rate = np.array([0.01, -0.02])
    return [q, wrench, position, np.array(start_orientation), twist, base, base_rate]


@pytest.mark.parametrize("parameters", [vamm.paper_nominal_gains, vamm.paper_variable_parameters,
                                        vamm.paper_tank_parameters], ids=["fixed", "variable", "tank"])
def test_controller_step_returns_the_status_with_a_zero_command_and_leaves_no_trace(parameters):
    clean = vamm.Controller(make_wmm(), parameters())
    injected = vamm.Controller(make_wmm(), parameters())
    pose = np.array(make_wmm().ee_pose(Q0_POSE_Q))
    position = pose[:3, 3]
    from_matrix = np.asarray(vamm.quat_from_rotation_matrix(pose[:3, :3]))
    for c in (clean, injected):
        c.reset(position, from_matrix)
    n = 10 + 6 + 3 + 4 + 6 + 2 + 2
    for k in range(n + len(BAD_DT)):
        good = controller_inputs(k, position, from_matrix)
        which = k % (n + len(BAD_DT))
        if which < n:
            assert injected.step(*spoiled(good, which, BAD[k % 3]), 1e-3) == vamm.Status.NON_FINITE_INPUT
        else:
            assert injected.step(*good, BAD_DT[which - n]) == vamm.Status.INVALID_TIME_STEP
        assert not np.any(injected.command)
        assert clean.step(*good, 1e-3) == vamm.Status.OK
        assert injected.step(*good, 1e-3) == vamm.Status.OK
        assert np.array_equal(injected.command, clean.command)
    assert np.linalg.norm(clean.command) > 1e-3


def test_prioritized_resolution_reports_non_finite_input_with_a_zero_velocity():
    rng = np.random.default_rng(3)
    j = np.asfortranarray(rng.standard_normal((6, 11)))
    jb = np.asfortranarray(rng.standard_normal((2, 11)))
    xe, xb = rng.standard_normal(6), rng.standard_normal(2)
    good = vamm.prioritized_velocity(j, jb, xe, xb)
    assert good.status == vamm.Status.OK and np.linalg.norm(good.velocity) > 0
    for index in range(66 + 22 + 6 + 2):
        args = spoiled([j, jb, xe, xb], index, BAD[index % 3])
        result = vamm.prioritized_velocity(np.asfortranarray(args[0]), np.asfortranarray(args[1]), *args[2:])
        assert result.status == vamm.Status.NON_FINITE_INPUT
        assert not np.any(result.velocity)
        with pytest.raises(VammError):
            checked(result)
    again = vamm.prioritized_velocity(j, jb, xe, xb)
    assert np.array_equal(again.velocity, good.velocity)


def test_task_stack_push_refuses_non_finite_input_and_keeps_the_stack():
    rng = np.random.default_rng(4)
    j = np.asfortranarray(rng.standard_normal((3, 7)))
    x = rng.standard_normal(3)
    stack = vamm.TaskStack(7)
    assert stack.push(j, x) == vamm.Status.OK
    before = (np.array(stack.velocity), np.array(stack.null_projector), stack.levels)
    j2 = np.asfortranarray(rng.standard_normal((2, 7)))
    x2 = rng.standard_normal(2)
    for index in range(14 + 2):
        args = spoiled([j2, x2], index, BAD[index % 3])
        assert stack.push(np.asfortranarray(args[0]), args[1]) == vamm.Status.NON_FINITE_INPUT
        assert np.array_equal(stack.velocity, before[0])
        assert np.array_equal(stack.null_projector, before[1])
        assert stack.levels == before[2]
    # The second level then lands as it would have without the refusals: J_1 v is still x_1 exactly
    # (the second level acts in the null space of the first).
    assert stack.push(j2, x2) == vamm.Status.OK
    np.testing.assert_allclose(j @ stack.velocity, x, atol=1e-12)
    np.testing.assert_allclose(j2 @ stack.velocity, x2, atol=1e-9)


def door_start():
    r = vamm.quat_from_euler_xyz(-math.pi / 2, math.pi / 2, -math.pi / 2)
    return np.array([0.738, -0.025, 1.195]), np.asarray(r)


def test_door_sequencer_refuses_bad_input_with_zero_rates_and_continues():
    clean = vamm.DoorSequencer(vamm.Door())
    position, orientation = door_start()
    for index in range(3 + 4 + 3):
        args = spoiled([position, orientation, np.zeros(3)], index, BAD[index % 3])
        assert clean.plan(*args) == vamm.PlanStatus.NON_FINITE_INPUT
        with pytest.raises(VammError, match="non"):
            checked(clean.plan(*args), "plan")
    assert clean.plan(position, orientation, np.zeros(3)) == vamm.PlanStatus.OK
    injected = vamm.DoorSequencer(vamm.Door())
    assert injected.plan(position, orientation, np.zeros(3)) == vamm.PlanStatus.OK
    for k in range(3000):
        time_before, pose_before = injected.time, np.array(injected.ee_position)
        assert injected.update(BAD_DT[k % 5]) == vamm.Status.INVALID_TIME_STEP
        assert not np.any(injected.ee_twist) and not np.any(injected.base_rate)
        assert injected.time == time_before and np.array_equal(injected.ee_position, pose_before)
        assert clean.update(1e-3) == vamm.Status.OK
        assert injected.update(1e-3) == vamm.Status.OK
        assert injected.time == clean.time
        assert np.array_equal(injected.ee_position, clean.ee_position)
        assert np.array_equal(injected.ee_twist, clean.ee_twist)
        assert np.array_equal(injected.base_pose, clean.base_pose)
    assert np.linalg.norm(clean.ee_twist) > 0 or np.linalg.norm(clean.base_rate) > 0


def test_checked_mode_raises_a_value_error_naming_the_call_and_keeping_the_status():
    a = vamm.FixedAdmittance(vamm.paper_nominal_gains())
    args = admittance_inputs(0)
    assert call(a.step, *args, 1e-3) == vamm.Status.OK
    assert checked(vamm.Status.OK) == vamm.Status.OK
    bad = spoiled(args, 13, math.nan)
    with pytest.raises(ValueError, match=r"step: non-finite input") as caught:
        call(a.step, *bad, 1e-3)
    assert isinstance(caught.value, VammError)
    assert caught.value.status == vamm.Status.NON_FINITE_INPUT
    with pytest.raises(VammError, match="invalid time step") as caught:
        checked(a.step(*args, -1.0), "admittance")
    assert caught.value.status == vamm.Status.INVALID_TIME_STEP
    with pytest.raises(TypeError):
        checked(3)

"""The admittance bindings against analytic solutions and the acceptance properties of the gain laws."""

import math

import numpy as np
import pytest

import vamm

IDENTITY = np.array([1.0, 0, 0, 0])
ZERO3 = np.zeros(3)
ZERO6 = np.zeros(6)


def second_order_step(m, b, k, f, t):
    wn, zeta = math.sqrt(k / m), b / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - zeta**2)
    return f / k * (1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t)))


@pytest.mark.parametrize("dt", [1e-3, 1e-2])
def test_translational_step_response_matches_the_analytic_solution(dt):
    adm = vamm.FixedAdmittance(vamm.paper_nominal_gains())
    f = np.array([10.0, 0, 0, 0, 0, 0])
    n = int(round(6.0 / dt))
    x = np.empty(n)
    for i in range(n):
        assert adm.step(ZERO3, IDENTITY, ZERO6, f, dt) == vamm.Status.OK
        x[i] = adm.compliant_position[0]
    t = dt * np.arange(1, n + 1)
    np.testing.assert_allclose(x, second_order_step(400, 800, 1600, 10, t), atol=1e-3 * 10 / 1600)


def test_gains_alpha_and_tank_energy_are_readable():
    var = vamm.VariableAdmittance(vamm.paper_variable_parameters())
    tank = vamm.EnergyTankAdmittance(vamm.paper_tank_parameters())
    assert np.all(var.alpha == 0)
    f = np.array([0.0, 20.0, 0, 0, 0, 0])
    for _ in range(500):
        var.step(ZERO3, IDENTITY, ZERO6, f, 1e-3)
        tank.step(ZERO3, IDENTITY, ZERO6, f, 1e-3)
    expected_alpha = 400 / (80 + 400)
    assert var.alpha[0] == pytest.approx(expected_alpha, rel=1e-6)  # filter settled after 25 time constants
    assert var.gains.translational.stiffness[0] == pytest.approx((1 - expected_alpha) * 1600, rel=1e-5)
    assert var.gains.translational.damping[1] == pytest.approx(100.0)  # eq. 16 floor at 20 N
    assert var.gains.translational.mass[1] == pytest.approx(50.0)  # eq. 17
    params = vamm.paper_tank_parameters()
    assert params.tank.min_energy <= tank.tank_energy <= params.tank.max_energy
    assert tank.lyapunov.storage == pytest.approx(tank.storage)
    assert var.lyapunov.rate_condition_met


def test_the_compliant_frame_yields_along_the_wrench_and_returns():
    adm = vamm.VariableAdmittance(vamm.paper_variable_parameters(), position=[0.5, 0, 0.9],
                                  orientation=vamm.quat_from_euler_xyz(-np.pi / 2, np.pi / 2, -np.pi / 2))
    ref_p, ref_q = np.array([0.5, 0, 0.9]), vamm.quat_from_euler_xyz(-np.pi / 2, np.pi / 2, -np.pi / 2)
    push = np.array([10.0, 0, 0, 0, 0, 0.5])
    for _ in range(2000):
        adm.step(ref_p, ref_q, ZERO6, push, 1e-3)
    assert adm.compliant_position[0] > 0.5
    assert vamm.quat_error(adm.compliant_orientation, ref_q)[2] > 0
    for _ in range(20000):
        adm.step(ref_p, ref_q, ZERO6, ZERO6, 1e-3)
    np.testing.assert_allclose(adm.compliant_position, ref_p, atol=1e-6)


def test_non_finite_input_gives_an_error_status_and_a_zero_twist():
    adm = vamm.FixedAdmittance(vamm.paper_nominal_gains())
    adm.step(ZERO3, IDENTITY, ZERO6, np.full(6, 3.0), 1e-3)
    before = adm.compliant_position.copy()
    bad = np.full(6, 3.0)
    bad[2] = np.nan
    status = adm.step(ZERO3, IDENTITY, ZERO6, bad, 1e-3)
    assert status == vamm.Status.NON_FINITE_INPUT and not status.ok
    assert np.all(adm.compliant_twist == 0)
    np.testing.assert_array_equal(adm.compliant_position, before)
    assert adm.step(ZERO3, IDENTITY, ZERO6, ZERO6, 0.0) == vamm.Status.INVALID_TIME_STEP


def test_bad_configuration_raises_value_error_naming_the_field():
    g = vamm.paper_nominal_gains()
    t = g.translational
    t.mass = np.array([400.0, -1.0, 300.0])
    g.translational = t
    with pytest.raises(ValueError, match="translational.mass = -1"):
        vamm.FixedAdmittance(g)
    p = vamm.paper_variable_parameters()
    p.gamma = 1.5
    with pytest.raises(ValueError, match="gamma"):
        vamm.VariableAdmittance(p)
    tp = vamm.paper_tank_parameters()
    tp.tank = vamm.TankParameters(initial_energy=5.0, min_energy=0.0, max_energy=1.0)
    with pytest.raises(ValueError, match="tank.initial_energy"):
        vamm.EnergyTankAdmittance(tp)


def test_hand_guiding_orders_the_three_laws():
    def run(adm, dt=1e-3):
        peak = work = 0.0
        for k in range(int(round(10 / dt))):
            t = k * dt
            s = min(max((t - 1.95) / 2.5, 0.0), 1.0)
            anchor = 0.02 * s**3 * (10 - 15 * s + 6 * s * s)
            rate = 0.02 * 30 * s * s * (1 - s) ** 2 / 2.5 if 1.95 < t < 4.45 else 0.0
            x, v = adm.compliant_position[0], adm.compliant_twist[0]
            f = 8000 * (anchor - x) + 60 * (rate - v) if t < 5.42 else 0.0
            adm.step(ZERO3, IDENTITY, ZERO6, np.array([f, 0, 0, 0, 0, 0]), dt)
            peak = max(peak, abs(f))
            work += f * 0.5 * (v + adm.compliant_twist[0]) * dt
        return peak, work

    fixed = run(vamm.FixedAdmittance(vamm.paper_nominal_gains()))
    tank = run(vamm.EnergyTankAdmittance(vamm.paper_tank_parameters()))
    variable = run(vamm.VariableAdmittance(vamm.paper_variable_parameters()))
    assert variable[0] < tank[0] < fixed[0] and variable[0] <= fixed[0] / 2
    assert variable[1] < tank[1] < fixed[1] and variable[1] <= fixed[1] / 2


def test_docstrings_present():
    for cls in [vamm.FixedAdmittance, vamm.VariableAdmittance, vamm.EnergyTankAdmittance]:
        assert cls.__doc__ and cls.step.__doc__

"""Physics bookkeeping: efficiency law, motor, spring (numpy and casadi give the same)."""

import casadi as ca
import numpy as np
import pytest

from specta_mj import catalog
from specta_mj import physics as ph


@pytest.mark.parametrize("eta", [0.59, 0.7, 0.9])
def test_gearbox_loses_one_minus_eta_of_the_entering_power_both_ways(eta):
    n, T_out, w_out = 109.0, 1.3, 0.8
    # motor drives the load: the motor supplies T/(n eta) at n w
    P_in = ph.gearbox_input_torque(T_out, w_out, n, eta) * n * w_out
    loss = ph.gearing_loss_W(T_out, w_out, eta)
    assert loss == pytest.approx((1 - eta) * P_in)
    assert P_in - loss == pytest.approx(T_out * w_out)
    # load back-drives: power T|w| enters from the load side, the motor receives eta of it
    P_in_load = T_out * w_out
    T_motor = ph.gearbox_input_torque(T_out, -w_out, n, eta)
    received = -T_motor * n * (-w_out)
    assert received == pytest.approx(eta * P_in_load)
    assert ph.gearing_loss_W(T_out, -w_out, eta) == pytest.approx((1 - eta) * P_in_load)


def test_smoothed_efficiency_matches_exact_law_away_from_zero_power():
    P = np.array([-5.0, -0.5, 0.5, 5.0])
    exact = ph.efficiency_factor(P, 0.59)
    smooth = ph.efficiency_factor(P, 0.59, eps_W=1e-3)
    np.testing.assert_allclose(smooth, exact, rtol=1e-12)
    # the smoothed loss never goes negative and never exceeds the exact one
    P = np.linspace(-0.1, 0.1, 2001)
    T = np.ones_like(P)
    smooth_loss = ph.gearing_loss_W(T, P, 0.59, eps_W=1e-2)
    exact_loss = ph.gearing_loss_W(T, P, 0.59)
    assert np.all(smooth_loss >= 0)
    assert np.all(smooth_loss <= exact_loss + 1e-15)
    # shortfall bounded by 0.25 eps (the allowance quoted by the schedule bounds)
    assert np.max(exact_loss - smooth_loss) <= 0.25 * 1e-2


def test_numpy_and_casadi_give_the_same_numbers():
    x = ca.SX.sym("x")
    for fn in (
        lambda v: ph.efficiency_factor(v, 0.7, 0.01),
        lambda v: ph.gearing_loss_W(2.0, v, 0.59, 0.01),
        lambda v: ph.spring_torque(catalog.SR89, v, v - 3.0, 0.1, True, 0.01),
        lambda v: ph.spring_stored_energy_J(catalog.SR89, v, True),
    ):
        f = ca.Function("f", [x], [fn(x)])
        for val in (0.3, 2.0, 9.0):
            assert float(f(val)) == pytest.approx(float(fn(np.array(val))), rel=1e-12)


def test_spring_rising_region_and_stored_energy():
    sp = catalog.SR89
    assert ph.spring_static_torque(sp, 0.0) == 0.0
    assert ph.spring_static_torque(sp, sp.rising_rad / 2) == pytest.approx(sp.T_spring / 2)
    assert ph.spring_static_torque(sp, 20.0) == pytest.approx(sp.T_spring)
    assert ph.spring_static_torque(sp, 0.0, rising_region=False) == sp.T_spring
    # stored energy is the integral of the static torque
    th = np.linspace(0, sp.full_rad, 20001)
    E_num = ph.trapezoid(ph.spring_static_torque(sp, th), th)
    assert ph.spring_stored_energy_J(sp, sp.full_rad) == pytest.approx(E_num, rel=1e-6)
    # hysteresis: 10 % more torque winding, 10 % less unwinding
    assert ph.spring_torque(sp, 20.0, 1.0, 0.1) == pytest.approx(0.33)
    assert ph.spring_torque(sp, 20.0, -1.0, 0.1) == pytest.approx(0.27)


def test_motor_voltage_and_power_balance():
    m = catalog.EC4POLE22
    I, w = 2.0, 300.0
    U = ph.motor_voltage(m, I, w)
    assert U * I == pytest.approx(ph.joule_loss_W(m, I) + m.k_t * I * w)

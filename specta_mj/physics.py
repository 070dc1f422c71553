"""The physics bookkeeping, written once: motor, gearbox efficiency, spring, losses.

Every function works on floats, numpy arrays and casadi symbols alike, so the optimal-control
problem, the stiff baseline and the MuJoCo co-simulation's ledger share one implementation of
each equation (spec section 2).

Direction-dependent efficiency is non-smooth where the power changes sign. With
``eps_W = 0`` the exact law is used (``C = eta`` for power >= 0, ``1/eta`` otherwise). With
``eps_W > 0`` the sign is replaced by ``tanh(P / eps_W)`` so that IPOPT sees smooth
functions; the loss is then slightly under-counted while ``|P| < eps_W`` only. The gearing
loss ``T w (1/C - 1)`` stays >= 0 in both forms.
"""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np

from specta_mj.parts import MotorCfg, SpringCfg

Num = Any  # float | np.ndarray | casadi.SX | casadi.MX


def _symbolic(*xs: Num) -> bool:
    return any(isinstance(x, ca.SX | ca.MX) for x in xs)


def sign(x: Num, eps: float = 0.0, zero: float = 0.0) -> Num:
    """Sign of ``x``; ``tanh(x / eps)`` when ``eps > 0``; ``zero`` at exactly 0 otherwise."""
    if eps > 0:
        return ca.tanh(x / eps) if _symbolic(x) else np.tanh(np.asarray(x) / eps)
    if _symbolic(x):
        return ca.if_else(x > 0, 1, ca.if_else(x < 0, -1, zero))
    x = np.asarray(x, dtype=float)
    return np.where(x > 0, 1.0, np.where(x < 0, -1.0, zero))


def efficiency_factor(power_W: Num, eta: float, eps_W: float = 0.0) -> Num:
    """Efficiency function ``C`` of a gearbox of maximum efficiency ``eta``.

    .. math:: C = \\eta^{\\mathrm{sign}(P)}

    ``power_W`` is the power delivered at the gearbox output (``T_out w_out``): positive when
    the motor drives the load (``C = eta``), negative when the load back-drives (``C = 1/eta``).
    At exactly zero power the exact law takes ``C = eta``.
    """
    if eta == 1.0:
        return 1.0 + 0.0 * power_W
    s = sign(power_W, eps_W, zero=1.0)
    return ca.exp(s * math.log(eta)) if _symbolic(s) else np.exp(s * math.log(eta))


def gearbox_input_torque(T_out: Num, w_out: Num, n: float, eta: float, eps_W: float = 0.0) -> Num:
    """Torque at the motor side of a gearbox delivering ``T_out`` at speed ``w_out`` [N m].

    .. math:: T_{in} = T_{out} / (n\\, C(T_{out} w_{out}))
    """
    return T_out / (n * efficiency_factor(T_out * w_out, eta, eps_W))


def gearing_loss_W(T_out: Num, w_out: Num, eta: float, eps_W: float = 0.0) -> Num:
    """Power dissipated in a gearbox, ``T w (1/C - 1)`` (>= 0) [W]."""
    P = T_out * w_out
    return P * (1.0 / efficiency_factor(P, eta, eps_W) - 1.0)


def motor_voltage(motor: MotorCfg, I_A: Num, w_rad_s: Num) -> Num:
    """Terminal voltage ``U = R I + k_t w`` [V]."""
    return motor.R * I_A + motor.k_t * w_rad_s


def motor_current(
    motor: MotorCfg, J_kg_m2: float, accel_rad_s2: Num, w_rad_s: Num, load_N_m: Num
) -> Num:
    """Current for the motor equation ``J dw/dt + nu w = k_t I - T_load`` [A]."""
    return (J_kg_m2 * accel_rad_s2 + motor.nu * w_rad_s + load_N_m) / motor.k_t


def joule_loss_W(motor: MotorCfg, I_A: Num) -> Num:
    """Copper loss ``R I^2`` [W]."""
    return motor.R * I_A * I_A


def friction_loss_W(motor: MotorCfg, w_rad_s: Num) -> Num:
    """Viscous motor friction loss ``nu w^2`` [W]."""
    return motor.nu * w_rad_s * w_rad_s


def spring_static_torque(
    spring: SpringCfg, wind_rad: Num, rising_region: bool = True, smooth: float = 0.0
) -> Num:
    """Spring torque without hysteresis [N m].

    With ``rising_region`` the torque rises linearly from 0 at fully unwound to ``T_spring`` at
    the end of the rising region (linear is our assumption), flat after it; otherwise it is
    ``T_spring`` everywhere (the ideal constant-torque spring). ``smooth > 0`` rounds the
    corner at the end of the rising region over about ``smooth`` of its length
    (``min(1, x) ~ (1 + x - sqrt((1 - x)^2 + smooth^2)) / 2``), for the NLP.
    """
    if not rising_region or spring.rising_rad == 0:
        return spring.T_spring + 0.0 * wind_rad
    x = wind_rad / spring.rising_rad
    sym = _symbolic(x)
    if smooth > 0:
        sqrt = ca.sqrt if sym else np.sqrt
        return spring.T_spring * 0.5 * (1 + x - sqrt((1 - x) ** 2 + smooth**2))
    if sym:
        return spring.T_spring * ca.fmax(0, ca.fmin(1, x))
    return spring.T_spring * np.clip(x, 0.0, 1.0)


def spring_torque(
    spring: SpringCfg,
    wind_rad: Num,
    wind_rate_rad_s: Num,
    hysteresis: float = 0.0,
    rising_region: bool = True,
    eps_rad_s: float = 0.0,
) -> Num:
    """Torque the spring exerts against winding [N m].

    .. math:: T = T_s(\\theta) + h\\, T_s(\\theta)\\, \\mathrm{sign}(\\dot\\theta)

    ``hysteresis`` is the fraction ``h`` (0.1 for 10 %); it scales the static torque, so a
    spring in its rising region has proportionally less hysteresis (our assumption).
    """
    T_static = spring_static_torque(spring, wind_rad, rising_region)
    if hysteresis == 0.0:
        return T_static
    return T_static * (1.0 + hysteresis * sign(wind_rate_rad_s, eps_rad_s))


def spring_stored_energy_J(spring: SpringCfg, wind_rad: Num, rising_region: bool = True) -> Num:
    """Potential energy in the spring, ``int_0^theta T_s d theta`` [J]."""
    Ts = spring.T_spring
    if not rising_region or spring.rising_rad == 0:
        return Ts * wind_rad
    tr = spring.rising_rad
    if _symbolic(wind_rad):
        return ca.if_else(wind_rad <= tr, Ts * wind_rad**2 / (2 * tr), Ts * (wind_rad - tr / 2))
    w = np.asarray(wind_rad, dtype=float)
    return np.where(w <= tr, Ts * w**2 / (2 * tr), Ts * (w - tr / 2))


def trapezoid(y: np.ndarray, t: np.ndarray) -> float:
    """Trapezoidal integral of samples ``y`` over times ``t``."""
    y = np.asarray(y, dtype=float)
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))

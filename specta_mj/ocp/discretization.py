"""Time grid, lock-state segments and the Crank-Nicolson interval equations of the OCP.

States (speeds, wind angles) live at the ``N1`` nodes; accelerations are constant per
interval; currents are held constant over each interval (zero-order hold, so a current may
step where a clutch switches); every other interval quantity is the mean of its two nodes
(``x_bar = (x_k + x_{k+1}) / 2``): the Crank-Nicolson (trapezoidal) rule on the states.
Electrical energy per interval is ``h (R I_k^2 + k_t I_k w_bar)``, with the same means as the
motor equation, so the discrete energy balance closes exactly
(``h k_t I_k w_bar = J (w_{k+1}^2 - w_k^2)/2 + h nu w_bar^2 + ...``) and the discrete energy
cannot be driven below the physical one by zig-zag speeds (the pitfall of per-node
accelerations with trapezoidal energy).

:func:`unit_intervals` and :func:`continuous_intervals` are written once and evaluated on
casadi symbols (to build the NLP) and on numpy arrays (for the ledger of a solution).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from specta_mj import physics as ph
from specta_mj.design import ContinuousUnitCfg, CTUnitCfg

RISING_SMOOTH = 0.02
"""Rounding of the rising region's corner in the OCP, as a fraction of its length."""

MODES = "LCD"
"""Mode letters: L locked, C charging, D connected (spec section 1)."""


def interval_segments(n_points: int, n_segments: int) -> np.ndarray:
    """Segment index of every interval: the segment that holds the interval's midpoint."""
    k = np.arange(n_points - 1)
    mid = (k + 0.5) / (n_points - 1)
    return np.minimum((mid * n_segments).astype(int), n_segments - 1)


def segment_edges(t: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """Node times where the lock state may switch: [t0, switch_1, ..., t_end]."""
    inner = [t[k + 1] for k in range(len(seg) - 1) if seg[k + 1] != seg[k]]
    return np.array([t[0], *inner, t[-1]])


def selection_matrix(seg: np.ndarray, n_segments: int) -> np.ndarray:
    """(N1 - 1, N2) 0/1 matrix mapping per-segment values to intervals."""
    M = np.zeros((len(seg), n_segments))
    M[np.arange(len(seg)), seg] = 1.0
    return M


def _mean(x):
    return 0.5 * (x[1:] + x[:-1])


def _diff(x):
    return x[1:] - x[:-1]


def _dot(M: np.ndarray, x):
    return ca.mtimes(M, x) if isinstance(x, ca.SX | ca.MX) else M @ x


@dataclass(frozen=True)
class SpringModel:
    """How a unit's spring is modelled in a solve."""

    hysteresis: float
    """Hysteresis fraction [-]."""
    rising_region: bool
    """Whether the rising region is modelled and usable."""
    wind_min_rad: float
    """Lowest allowed wind angle; also the start and end wind [rad]."""
    wind_max_rad: float
    """Highest allowed wind angle [rad]."""


def unit_intervals(
    unit: CTUnitCfg,
    spring: SpringModel,
    h: float,
    w_axis_bar,
    w,
    theta,
    I,
    c_charge,
    c_connect,
    eps_W: float,
    eps_rate: float,
) -> dict:
    """Interval quantities of one CT unit (arrays of length N1 - 1).

    Args:
        h: Interval length [s]. w_axis_bar: output-axis speed per interval [rad/s].
        w, theta: Motor speed [rad/s] and spring wind [rad] at the nodes.
        I: Current per interval [A].
        c_charge, c_connect: Per-interval weights of modes C and D (0/1, or in [0, 1] in a
            relaxation); locked is ``1 - c_charge - c_connect``.

    Returns:
        ``kinematics`` and ``motor`` residuals (zero when feasible), ``power_W`` (mean
        electrical power), the spring torque ``T``, and the ledger terms in J per interval.
    """
    m, gb, sp = unit.motor, unit.gearbox, unit.spring
    J = unit.J_motor_side
    w_bar = _mean(w)
    accel = _diff(w) / h
    drum_speed = w_bar / gb.n
    wind_rate = c_charge * drum_speed - c_connect * w_axis_bar
    dtheta = _diff(theta)
    T_static = 0.5 * (
        ph.spring_static_torque(sp, theta[1:], spring.rising_region, RISING_SMOOTH)
        + ph.spring_static_torque(sp, theta[:-1], spring.rising_region, RISING_SMOOTH)
    )
    T = T_static * (1.0 + spring.hysteresis * ph.sign(wind_rate, eps_rate))
    if spring.hysteresis == 0.0:
        T = T_static
    T_motor_side = ph.gearbox_input_torque(T, drum_speed, gb.n, gb.eta, eps_W)
    return {
        "kinematics": dtheta - h * wind_rate,
        "motor": J * accel + m.nu * w_bar + c_charge * T_motor_side - m.k_t * I,
        "power_W": ph.motor_voltage(m, I, w_bar) * I,
        "T": T,
        "joule_J": h * ph.joule_loss_W(m, I),
        "friction_J": h * ph.friction_loss_W(m, w_bar),
        "gearing_J": h * c_charge * ph.gearing_loss_W(T, drum_speed, gb.eta, eps_W),
        "kinetic_J": 0.5 * J * _diff(w * w),
        "delivered_J": h * c_charge * T * drum_speed,
        "to_axis_J": h * c_connect * T * w_axis_bar,
        "stored_J": T_static * dtheta,
        "hysteresis_J": (T - T_static) * dtheta,
    }


def continuous_intervals(unit: ContinuousUnitCfg, h: float, w_axis, T_q, I, eps_W: float) -> dict:
    """Interval quantities of the continuous unit (rigid on the output axis).

    Args:
        w_axis: Output-axis speed at the nodes [rad/s] (motor speed is ``n_q w_axis``).
        T_q: Torque the unit delivers to the axis, per interval [N m].
        I: Current per interval [A]; None: solve the motor equation for it (the continuous
            unit's current is fixed once its torque is).
    """
    m, gb = unit.motor, unit.gearbox
    J = unit.J_motor_side
    w = gb.n * w_axis
    w_bar, w_axis_bar = _mean(w), _mean(w_axis)
    T_motor_side = ph.gearbox_input_torque(T_q, w_axis_bar, gb.n, gb.eta, eps_W)
    accel = _diff(w) / h
    if I is None:
        I = ph.motor_current(m, J, accel, w_bar, T_motor_side)
    return {
        "I": I,
        "motor": J * accel + m.nu * w_bar + T_motor_side - m.k_t * I,
        "power_W": ph.motor_voltage(m, I, w_bar) * I,
        "joule_J": h * ph.joule_loss_W(m, I),
        "friction_J": h * ph.friction_loss_W(m, w_bar),
        "gearing_J": h * ph.gearing_loss_W(T_q, w_axis_bar, gb.eta, eps_W),
        "kinetic_J": 0.5 * J * _diff(w * w),
        "delivered_J": h * T_q * w_axis_bar,
    }


mean = _mean
dot = _dot

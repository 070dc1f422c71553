"""The stiff baseline: one motor + gearbox on the link, current by inverse dynamics.

.. math:: k_t I = (J_m + J_{gb})\\, n \\ddot\\theta + \\nu n \\dot\\theta
          + T_{link} / (n\\, C(T_{link} \\dot\\theta))

Integrated on the task's time grid with the trapezoidal rule. The power balance holds at
every sample, so the ledger closes to round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from specta_mj import physics as ph
from specta_mj.design import StiffDesign
from specta_mj.energy import UnitEnergy
from specta_mj.task import TaskProfile


@dataclass(frozen=True)
class StiffResult:
    """Stiff actuator on the task: time series and energy ledger."""

    t: np.ndarray
    current_A: np.ndarray
    voltage_V: np.ndarray
    motor_speed_rad_s: np.ndarray
    torque_N_m: np.ndarray
    """Torque at the gearbox output (= link torque) [N m]."""
    power_W: np.ndarray
    """Electrical power ``U I`` [W]."""
    energy: UnitEnergy
    violations: tuple[str, ...]
    """Data-sheet bounds the task exceeds (empty when all hold)."""


def stiff_baseline(design: StiffDesign, profile: TaskProfile) -> StiffResult:
    """Inverse dynamics and loss ledger of the stiff actuator on a sampled task."""
    m, gb = design.motor, design.gearbox
    n = gb.n
    w_m = n * profile.omega
    a_m = n * profile.alpha
    T_link = profile.torque
    T_in = ph.gearbox_input_torque(T_link, profile.omega, n, gb.eta)
    I = ph.motor_current(m, design.J_motor_side, a_m, w_m, T_in)
    U = ph.motor_voltage(m, I, w_m)
    P = U * I
    t = profile.t
    integ = ph.trapezoid
    energy = UnitEnergy(
        name=design.name,
        energy_J=integ(P, t),
        energy_no_regen_J=integ(np.maximum(P, 0.0), t),
        joule_J=integ(ph.joule_loss_W(m, I), t),
        friction_J=integ(ph.friction_loss_W(m, w_m), t),
        gearing_J=integ(ph.gearing_loss_W(T_link, profile.omega, gb.eta), t),
        kinetic_J=integ(design.J_motor_side * a_m * w_m, t),
        delivered_J=integ(T_link * profile.omega, t),
    )
    violations = []
    if np.max(np.abs(I)) > m.I_nom * (1 + 1e-9):
        violations.append(f"|I| = {np.max(np.abs(I)):.3g} A > I_nom {m.I_nom:g} A")
    if np.max(np.abs(U)) > m.U_max:
        violations.append(f"|U| = {np.max(np.abs(U)):.3g} V > U_max {m.U_max:g} V")
    if np.max(np.abs(w_m)) > m.w_max:
        violations.append(f"|w| = {np.max(np.abs(w_m)):.4g} rad/s > w_max {m.w_max:.4g} rad/s")
    if np.max(np.abs(T_link)) > gb.T_max:
        violations.append(f"|T| = {np.max(np.abs(T_link)):.3g} N m > T_max {gb.T_max:g} N m")
    return StiffResult(
        t=t,
        current_A=I,
        voltage_V=U,
        motor_speed_rad_s=w_m,
        torque_N_m=T_link,
        power_W=P,
        energy=energy,
        violations=tuple(violations),
    )

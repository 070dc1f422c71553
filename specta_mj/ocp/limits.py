"""Up-front check that a task is within reach of a design's data-sheet limits."""

from __future__ import annotations

import numpy as np

from specta_mj import physics as ph
from specta_mj.design import SpectaDesign
from specta_mj.exceptions import TaskBeyondLimitsError
from specta_mj.task import TaskCfg, TaskProfile


def axis_torque_capacity(design: SpectaDesign, hysteresis: float) -> float:
    """Largest torque the units can put on the output axis [N m]."""
    cq = design.continuous
    T_q = min(cq.gearbox.T_max, cq.motor.k_t * cq.motor.I_nom * cq.gearbox.n * cq.gearbox.eta)
    return T_q + sum(u.spring.T_spring * (1 + hysteresis) for u in design.ct_units)


def check_task(
    design: SpectaDesign, task: TaskCfg, profile: TaskProfile, eta_out: float, hysteresis: float
) -> None:
    """Raise TaskBeyondLimitsError naming the task field when the design cannot do the task."""
    og = design.output_gearbox
    cap_link = og.n * eta_out * axis_torque_capacity(design, hysteresis)
    need = float(np.max(np.abs(profile.torque)))
    if need > cap_link:
        ld = task.load
        s = np.abs(np.sin(profile.theta))
        dyn = np.abs(ld.J_out * profile.alpha + ld.nu_out * profile.omega)
        ok = s > 1e-6
        mgl_max = float(np.min((cap_link - dyn[ok]) / s[ok])) if ok.any() else 0.0
        raise TaskBeyondLimitsError(
            f"MgL = {ld.MgL:g} N m is beyond the limits of {design.name}: the task needs "
            f"{need:.3g} N m at the link, the units give at most {cap_link:.3g} N m "
            f"(allowed MgL <= {max(mgl_max, 0.0):.3g} N m for this trajectory)"
        )
    cq = design.continuous
    w_motor = cq.gearbox.n * og.n * np.abs(profile.omega)
    T_axis = np.abs(ph.gearbox_input_torque(profile.torque, profile.omega, og.n, eta_out))
    I_min = np.maximum(T_axis - sum(u.spring.T_spring for u in design.ct_units), 0.0) / (
        cq.gearbox.n * cq.motor.k_t
    )
    U_need = cq.motor.R * I_min + cq.motor.k_t * w_motor
    if np.max(w_motor) > cq.motor.w_max or np.max(U_need) > cq.motor.U_max:
        raise TaskBeyondLimitsError(
            f"theta_level = {task.theta_level_deg:g} deg, dtheta = {task.dtheta_deg:g} deg are "
            f"beyond the limits of {design.name}: the link moves at up to "
            f"{np.max(np.abs(profile.omega)):.3g} rad/s, {cq.name}'s motor would need "
            f"{np.max(w_motor):.4g} rad/s and {np.max(U_need):.3g} V (allowed "
            f"{cq.motor.w_max:.4g} rad/s, {cq.motor.U_max:g} V)"
        )

"""Task -> NLP parameters: interval length, output-axis speed and required axis torque."""

from __future__ import annotations

import numpy as np

from specta_mj import physics as ph
from specta_mj.design import SpectaDesign
from specta_mj.task import TaskCfg, TaskProfile


def output_eta(design: SpectaDesign, eta_out: float | None) -> float:
    """Output gearbox efficiency in force (the option overrides the design)."""
    return design.output_gearbox.eta if eta_out is None else eta_out


def task_params(
    design: SpectaDesign, task: TaskCfg, n_points: int, eta_out: float | None
) -> tuple[np.ndarray, TaskProfile, np.ndarray, np.ndarray]:
    """Sample the task and map the link's needs to the output axis.

    Returns:
        ``(params, profile, w_axis, T_axis)``: the NLP parameter vector, the link profile, the
        axis speed ``n_out w_link`` and the axis torque ``T_link / (n_out C_out)`` at nodes.
    """
    t = task.grid(n_points)
    prof = task.profile(t)
    og = design.output_gearbox
    w_axis = og.n * prof.omega
    T_axis = ph.gearbox_input_torque(prof.torque, prof.omega, og.n, output_eta(design, eta_out))
    h = t[1] - t[0]
    return np.concatenate([[h], w_axis, T_axis]), prof, w_axis, T_axis

"""The bench's controller (spec section 7), replaying an energy-optimal solution.

* CT motors: position-controlled (PD at the rotor) to the OCP's motor trajectory, with the
  OCP's current as feedforward, as on the bench.
* continuous unit: the OCP's current as feedforward plus PD feedback on the link's tracking
  error against the task's reference. The feedback acts at the rotor, whose angle is
  ``n n_out`` times the link angle through the rigid gear train (gear slip < 1e-5 rad), so
  ``kp (n n_out) e_link`` is feedback on the link error.
* lock commands: the solution's schedule, one mode letter per segment.

Between nodes the OCP holds each current constant (zero-order hold) and each acceleration
constant (Crank-Nicolson), so the reference angle is quadratic within an interval.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.base import ControlContext, Controller, ControlPlan, MotorPlan
from specta_mj import validate as v


@dataclass(frozen=True, kw_only=True)
class OcpTrackingCfg:
    """Gains of the default controller, as closed-loop bandwidths of each PD loop."""

    ct_bandwidth_hz: float = 30.0
    """Position loop of a CT motor (charging load: rotor + drum) [Hz]."""
    continuous_bandwidth_hz: float = 20.0
    """Link-tracking loop of the continuous unit (rotor + rigid drivetrain + link) [Hz]."""
    damping_ratio: float = 1.0
    """Damping ratio of every loop [-]."""

    def __post_init__(self) -> None:
        v.positive("ct_bandwidth_hz", self.ct_bandwidth_hz)
        v.positive("continuous_bandwidth_hz", self.continuous_bandwidth_hz)
        v.positive("damping_ratio", self.damping_ratio)


def interval_index(t_nodes: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Index of the OCP interval that holds each time ``t`` (clipped to the grid)."""
    k = np.searchsorted(t_nodes, t, side="right") - 1
    return np.clip(k, 0, len(t_nodes) - 2)


def node_trajectory(
    t_nodes: np.ndarray, angle: np.ndarray, speed: np.ndarray, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Angle and speed at ``t`` with the acceleration constant over each interval.

    .. math:: \\theta = \\theta_k + w_k \\tau + a_k \\tau^2 / 2,\\quad
              a_k = (w_{k+1} - w_k) / h_k
    """
    k = interval_index(t_nodes, t)
    h = t_nodes[k + 1] - t_nodes[k]
    a = (speed[k + 1] - speed[k]) / h
    tau = np.clip(t - t_nodes[k], 0.0, h)
    return angle[k] + speed[k] * tau + 0.5 * a * tau * tau, speed[k] + a * tau


def _pd(J: float, bandwidth_hz: float, zeta: float) -> tuple[float, float]:
    w = 2 * math.pi * bandwidth_hz
    return J * w * w, 2 * zeta * J * w


class OcpTracking(Controller):
    """Feedforward from the solution plus the bench's feedback loops (module docstring)."""

    name = "ocp-tracking"

    def __init__(self, cfg: OcpTrackingCfg | None = None):
        self.cfg = cfg or OcpTrackingCfg()

    def plan(self, ctx: ControlContext) -> ControlPlan:
        sol, t, mc = ctx.solution, ctx.t_steps_s, ctx.model_cfg
        design = sol.design
        tn = sol.t
        k = interval_index(tn, t)
        motors: dict[str, MotorPlan] = {}
        for unit in design.ct_units:
            us = sol.unit(unit.name)
            ang, spd = node_trajectory(tn, us.motor_angle_rad, us.motor_speed_rad_s, t)
            J = unit.J_motor_side + mc.drum_inertia / unit.gearbox.n**2
            kp, kv = _pd(J, self.cfg.ct_bandwidth_hz, self.cfg.damping_ratio)
            motors[unit.name] = MotorPlan(
                current_ff_A=us.current_A[k], angle_ref_rad=ang, speed_ref_rad_s=spd,
                kp_N_m_rad=kp, kv_N_m_s_rad=kv,
            )  # fmt: skip
        c = design.continuous
        us = sol.unit(c.name)
        ratio = c.gearbox.n * design.output_gearbox.n
        prof = sol.task.profile(t)
        theta0 = float(sol.task.profile(np.array([0.0])).theta[0])
        J_link = (
            sol.task.load.J_out / design.output_gearbox.n**2 + mc.axis_inertia
        ) / c.gearbox.n**2
        J = c.J_motor_side + J_link
        kp, kv = _pd(J, self.cfg.continuous_bandwidth_hz, self.cfg.damping_ratio)
        motors[c.name] = MotorPlan(
            current_ff_A=us.current_A[k],
            angle_ref_rad=us.motor_angle_rad[0] + ratio * (prof.theta - theta0),
            speed_ref_rad_s=ratio * prof.omega,
            kp_N_m_rad=kp,
            kv_N_m_s_rad=kv,
        )
        edges = np.asarray(sol.segment_edges_s, dtype=float)
        n_seg = len(edges) - 1
        modes = [
            {u.name: sol.unit(u.name).schedule[s] for u in design.ct_units} for s in range(n_seg)
        ]
        return ControlPlan(motors=motors, switch_times_s=edges[:-1], switch_modes=modes)

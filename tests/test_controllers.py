"""Controllers: the OCP-tracking default, its interpolation, and a user-written controller."""

from __future__ import annotations

import numpy as np
import pytest
from test_cosim_fixture import hand_solution

from controllers import ControlContext, Controller, ControlPlan, MotorPlan, OcpTracking
from controllers.ocp_tracking import node_trajectory
from specta_mj.cosim import rollout
from specta_mj.exceptions import ConfigError
from specta_mj.mjcf import ModelCfg
from specta_mj.parts import LoadCfg
from specta_mj.task import TaskCfg


def test_node_trajectory_hits_the_nodes_and_is_crank_nicolson():
    tn = np.linspace(0, 2, 5)
    w = np.array([0.0, 1.0, 3.0, 2.0, 0.0])
    ang = np.concatenate([[0.0], np.cumsum(np.diff(tn) * 0.5 * (w[1:] + w[:-1]))])
    a, s = node_trajectory(tn, ang, w, tn[:-1])
    np.testing.assert_allclose(a, ang[:-1], atol=1e-12)
    np.testing.assert_allclose(s, w[:-1], atol=1e-12)
    # Just before a node the quadratic reaches the next node's angle and speed.
    a, s = node_trajectory(tn, ang, w, tn[1:] - 1e-9)
    np.testing.assert_allclose(a, ang[1:], atol=1e-8)
    np.testing.assert_allclose(s, w[1:], atol=1e-6)


def test_plan_follows_the_schedule_and_the_task():
    sol = hand_solution({"unit1": "CDDDDDDC", "unit2": "LLLLLLLL"})
    t = np.arange(0, 50, 0.001)
    plan = OcpTracking().plan(ControlContext(sol, t, ModelCfg()))
    np.testing.assert_allclose(plan.switch_times_s, sol.segment_edges_s[:-1])
    assert "".join(m["unit1"] for m in plan.switch_modes) == "CDDDDDDC"
    cont = plan.motors["unit3"]
    ratio = sol.design.continuous.gearbox.n * sol.design.output_gearbox.n
    np.testing.assert_allclose(cont.angle_ref_rad, ratio * sol.task.profile(t).theta, atol=1e-9)
    assert cont.kp_N_m_rad > 0 and plan.motors["unit1"].kp_N_m_rad > 0


class FeedforwardOnly(Controller):
    """A user controller: the OCP's currents alone, no feedback."""

    name = "feedforward-only"

    def plan(self, ctx: ControlContext) -> ControlPlan:
        p = OcpTracking().plan(ctx)
        motors = {u: MotorPlan(current_ff_A=mp.current_ff_A) for u, mp in p.motors.items()}
        return ControlPlan(motors=motors, switch_times_s=p.switch_times_s,
                           switch_modes=p.switch_modes)  # fmt: skip


def test_feedback_is_what_keeps_the_link_on_track():
    sol = hand_solution({"unit1": "DDDDDDDD"})
    fb = rollout(sol)
    ff = rollout(sol, controller=FeedforwardOnly())
    assert ff.summary["controller"] == "feedforward-only"
    assert fb.summary["tracking_rms_deg"] <= 0.5
    assert ff.summary["tracking_rms_deg"] > 10 * fb.summary["tracking_rms_deg"]
    assert ff.ledger["residual_rel"] <= 0.005


def test_motor_plan_refuses_half_a_reference():
    with pytest.raises(ConfigError, match="angle_ref_rad/speed_ref_rad_s"):
        MotorPlan(current_ff_A=np.zeros(3), angle_ref_rad=np.zeros(3))
    with pytest.raises(ConfigError, match="kp_N_m_rad = 1.0 is invalid: allowed 0 without"):
        MotorPlan(current_ff_A=np.zeros(3), kp_N_m_rad=1.0)
    with pytest.raises(ConfigError, match="switch_modes"):
        ControlPlan(motors={}, switch_times_s=np.zeros(2), switch_modes=[{}])


class FullCurrentBurst(Controller):
    """Twice the continuous unit's nominal current for 0.3 s, then nothing; no feedback."""

    name = "full-current-burst"

    def plan(self, ctx: ControlContext) -> ControlPlan:
        p = OcpTracking().plan(ctx)
        motors = {u: MotorPlan(current_ff_A=np.zeros_like(mp.current_ff_A))
                  for u, mp in p.motors.items()}  # fmt: skip
        motor = ctx.solution.design.continuous.motor
        burst = np.where(ctx.t_steps_s < 0.3, 2 * motor.I_nom, 0.0)
        motors["unit3"] = MotorPlan(current_ff_A=burst)
        return ControlPlan(motors=motors, switch_times_s=p.switch_times_s[:1],
                           switch_modes=[{u: "L" for u in p.switch_modes[0]}])  # fmt: skip


def test_drivers_respect_current_and_voltage_limits():
    """Asking twice I_nom: the driver gives I_nom until the back-EMF leaves no voltage.

    No gravity (MgL 0), so the link is never back-driven faster than the supply allows.
    """
    task = TaskCfg(load=LoadCfg(MgL=0.0), t_rise=1.0, t_osc=4.0, t_return=1.0)
    sol = hand_solution({"unit1": "LLLLLLLL"}, task=task)
    res = rollout(sol, controller=FullCurrentBurst())
    assert res.ok, res.message
    motor = sol.design.continuous.motor
    i = res.log.meta["units"].index("unit3")
    current = res.log["current_A"][:, i]
    voltage = res.log["voltage_V"][:, i]
    assert np.max(np.abs(current)) <= motor.I_nom * (1 + 1e-9)
    assert current[0] == pytest.approx(motor.I_nom)
    # The voltage bound is refreshed every 10 ms: it may overshoot by what the speed
    # gains in that time, a fraction of a volt.
    assert np.max(np.abs(voltage)) <= motor.U_max + 0.5
    assert np.max(np.abs(voltage)) > 0.95 * motor.U_max  # the limit was reached
    # At the voltage limit the speed settles at (U_max - R I) / k_t, below no-load speed.
    w = res.log["motor_speed_rad_s"][:, i]
    assert np.max(w) <= (motor.U_max + 0.5) / motor.k_t

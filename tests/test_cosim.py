"""Rollouts of solutions: agreement with the OCP, the locks acting, divergence, bad input."""

from __future__ import annotations

import re

import numpy as np
import pytest
from test_cosim_fixture import hand_solution

from controllers import ControlContext, ControlPlan, MotorPlan, OcpTracking
from specta_mj import catalog
from specta_mj.cosim import CosimCfg, rollout
from specta_mj.design_io import with_override
from specta_mj.exceptions import SolutionFormatError
from specta_mj.mjcf import build_model
from specta_mj.task import TaskCfg


def _assert_bench_figures(res) -> None:
    s = res.summary
    assert res.ok, res.message
    assert abs(s["rel_diff"]) <= 0.03, s["rel_diff"]
    assert s["tracking_rms_deg"] <= 0.5
    assert s["ledger_residual_rel"] <= 0.005
    assert s["max_steady_slip_rad"] <= 1e-5, s["steady_slip_rad"]


@pytest.mark.parametrize("schedule", ["DDDDDDDD", "CDDDDDDC"])
def test_hand_made_schedules_roll_out_like_their_prediction(schedule):
    res = rollout(hand_solution({"unit1": schedule}))
    _assert_bench_figures(res)
    assert res.summary["switches"] == (2 if schedule[0] == "C" else 0)


@pytest.fixture(scope="module")
def ocp_solutions():
    ocp = pytest.importorskip("specta_mj.ocp")
    solver = ocp.OcpSolver(catalog.REFERENCE_SPECTA, ocp.SolveOptions())
    return {
        (tl, dt): solver.solve(TaskCfg(theta_level_deg=tl, dtheta_deg=dt))
        for tl, dt in ((70, 10), (120, 20))
    }


@pytest.mark.parametrize("point", [(70, 10), (120, 20)])
def test_ocp_solutions_roll_out_within_the_bench_figures(ocp_solutions, point):
    sol = ocp_solutions[point]
    assert sol.ok, sol.message
    res = rollout(sol)
    _assert_bench_figures(res)
    for u in res.summary["units"]:
        assert abs(u["diff_J"]) <= 0.03 * abs(res.summary["ocp_energy_J"])
    n_changes = sum(
        sum(a != b for a, b in zip(u.schedule, u.schedule[1:], strict=False))
        for u in sol.units
        if u.kind == "ct"
    )
    assert res.summary["switches"] == n_changes


def test_suppressed_clutch_changes_energy_and_wind_clearly():
    sol = hand_solution({"unit1": "DDDDDDDD"})
    ok = rollout(sol)
    bad = rollout(sol, cfg=CosimCfg(suppress=("unit1/gamma",)))
    assert bad.ok, bad.message
    e_ok, e_bad = ok.summary["energy_J"], bad.summary["energy_J"]
    assert abs(e_bad - e_ok) > 0.05 * e_ok
    w_ok, w_bad = ok.log["spring_wind_rad"][:, 0], bad.log["spring_wind_rad"][:, 0]
    assert np.max(np.abs(w_ok - w_bad)) > 5.0
    # Unconnected, the spring runs down to its safety stop (a soft stop: the impact at
    # ~350 rad/s sinks in a little for a few ms) and is held there, not below.
    t = bad.log["time_s"]
    assert np.min(w_bad[t > 1.0]) > -1e-4 and abs(w_bad[-1]) < 1e-4
    assert bad.summary["ledger_residual_rel"] <= 0.005


class _NanAfter(OcpTracking):
    """The default controller whose feedforward becomes NaN after t_nan."""

    def __init__(self, t_nan: float):
        super().__init__()
        self.t_nan = t_nan

    def plan(self, ctx: ControlContext) -> ControlPlan:
        p = super().plan(ctx)
        motors = dict(p.motors)
        mp = motors["unit3"]
        ff = np.where(ctx.t_steps_s >= self.t_nan, np.nan, mp.current_ff_A)
        motors["unit3"] = MotorPlan(
            current_ff_A=ff, angle_ref_rad=mp.angle_ref_rad, speed_ref_rad_s=mp.speed_ref_rad_s,
            kp_N_m_rad=mp.kp_N_m_rad, kv_N_m_s_rad=mp.kv_N_m_s_rad,
        )  # fmt: skip
        return ControlPlan(motors=motors, switch_times_s=p.switch_times_s,
                           switch_modes=p.switch_modes)  # fmt: skip


def test_divergence_stops_with_the_sim_time_and_keeps_the_log(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes its warning to MUJOCO_LOG.TXT in the cwd
    res = rollout(hand_solution({"unit1": "DDDDDDDD"}), controller=_NanAfter(2.0))
    assert res.status == "diverged"
    # Found at the next check (every 100 steps = 0.1 s), with the sim time in the message.
    t_msg = float(re.match(r"diverged at t = ([0-9.]+) s: ", res.message).group(1))
    assert 2.0 < t_msg <= 2.1 + 1e-9
    assert "NaN, Inf or a huge value in the controls" in res.message
    t = res.log["time_s"]
    assert 1.9 < t[-1] < t_msg
    assert np.all(np.isfinite(res.log["qpos"][:-1]))
    assert res.log.meta["status"] == "diverged"


def test_constraint_violation_beyond_tolerance_is_divergence():
    res = rollout(hand_solution({"unit1": "DDDDDDDD"}), cfg=CosimCfg(diverge_slip_rad=1e-12))
    assert res.status == "diverged"
    assert "violated by" in res.message and "rad" in res.message


def test_solution_for_another_design_is_refused():
    sol = hand_solution({"unit1": "DDDDDDDD"})
    other = with_override(catalog.REFERENCE_SPECTA, "unit2.gearbox.eta", 0.7)
    with pytest.raises(SolutionFormatError, match=r"the solution is for design "
                       r"'specta-reference' \(fingerprint [0-9a-f]{12}\), the model was built "
                       r"for fingerprint '[0-9a-f]{12}'"):  # fmt: skip
        rollout(sol, model=build_model(other))


def test_schedule_not_matching_the_segments_is_refused():
    sol = hand_solution({"unit1": "DDDDDDDD"})
    sol.units[0].schedule = "DDD"
    with pytest.raises(SolutionFormatError, match="unit1: schedule 'DDD' has 3 letters for 8"):
        rollout(sol)


def test_hysteresis_in_the_run_costs_energy():
    sol = hand_solution({"unit1": "DDDDDDDD"})
    ideal = rollout(sol)
    hyst = rollout(sol, cfg=CosimCfg(hysteresis=0.1))
    h = hyst.ledger["units"][0]["hysteresis_J"]
    # Coulomb hysteresis h T_s over the drum's path: the drum follows n_out theta.
    path = np.sum(np.abs(np.diff(hyst.log["spring_wind_rad"][:, 0])))
    assert h == pytest.approx(0.1 * catalog.SR89.T_spring * path, rel=0.02)
    assert hyst.summary["energy_J"] > ideal.summary["energy_J"] + 0.5 * h
    assert hyst.summary["ledger_residual_rel"] <= 0.005


def test_suppressed_clutch_on_an_ocp_solution(ocp_solutions):
    """The OCP's schedule with the recruited unit's output clutch failing to engage."""
    sol = ocp_solutions[(70, 10)]
    recruited = [u.name for u in sol.units if u.kind == "ct" and "D" in u.schedule]
    assert recruited, "the optimiser recruits a CT unit at (70, 10)"
    u = recruited[0]
    ok = rollout(sol)
    bad = rollout(sol, cfg=CosimCfg(suppress=(f"{u}/gamma",)))
    i = [x.name for x in sol.design.ct_units].index(u)
    assert abs(bad.summary["energy_J"] - ok.summary["energy_J"]) > 0.02 * ok.summary["energy_J"]
    dw = np.abs(bad.log["spring_wind_rad"][:, i] - ok.log["spring_wind_rad"][:, i])
    assert np.max(dw) > 1.0
    assert bad.summary["ledger_residual_rel"] <= 0.005


def test_solution_arrays_of_the_wrong_length_are_refused():
    sol = hand_solution({"unit1": "DDDDDDDD"})
    sol.units[-1].current_A = sol.units[-1].current_A[:-3]
    with pytest.raises(SolutionFormatError, match="unit3.current_A has 247 values, expected 250"):
        rollout(sol)

"""The loss ledger of a rollout: it closes, and its terms follow the physics laws."""

from __future__ import annotations

import numpy as np
import pytest
from test_cosim_fixture import hand_solution

from specta_mj import catalog, names
from specta_mj import physics as ph
from specta_mj.cosim import CosimCfg, rollout
from specta_mj.design_io import with_override
from specta_mj.mjcf import build_model, joint_dof


@pytest.fixture(scope="module")
def charged():
    """unit1 charges, drives the link, recharges; 10 % hysteresis in the run."""
    sol = hand_solution({"unit1": "CDDDDDDC"})
    return sol, rollout(sol, cfg=CosimCfg(hysteresis=0.1), keep_trace=True)


def test_ledger_closes_over_the_full_task(charged):
    _, res = charged
    led = res.ledger
    t = led["totals"]
    lhs = t["energy_J"]
    rhs = t["losses_J"] + t["kinetic_J"] + t["potential_J"] + t["spring_stored_J"]
    assert abs(lhs - rhs - led["residual_J"]) < 1e-9
    assert abs(led["residual_J"]) <= 0.005 * led["throughput_J"]
    assert led["throughput_J"] >= abs(lhs)
    # Every loss is a loss (>= 0) up to the soft constraints' elastic energy.
    for k in ("joule_J", "friction_J", "gearing_J", "output_gearbox_J", "link_damping_J",
              "hysteresis_J"):  # fmt: skip
        assert t[k] >= 0.0, k
    assert abs(t["clutch_slip_J"]) < 1e-3 * lhs


def test_units_sum_to_the_totals(charged):
    _, res = charged
    for k in ("energy_J", "joule_J", "friction_J", "gearing_J", "hysteresis_J"):
        assert sum(u[k] for u in res.ledger["units"]) == pytest.approx(res.ledger["totals"][k])


def test_spring_actuator_work_is_minus_the_stored_energy_change(charged):
    _, res = charged
    u1 = res.ledger["units"][0]
    assert u1["spring_work_J"] == pytest.approx(-u1["spring_stored_J"], abs=1e-6)


def test_applied_gearing_loss_is_the_efficiency_law(charged):
    """The continuous unit's gearing loss equals physics.gearing_loss_W of its torque."""
    sol, res = charged
    tr = res.trace
    m = build_model(sol.design)
    c = sol.design.continuous
    j = joint_dof(m, names.motor(c.name))
    n = c.gearbox.n
    T_out = -tr.constraint[:, j] * n  # torque the gearbox passes on to the output axis
    vbar = 0.5 * (tr.qvel[1:, j] + tr.qvel[:-1, j])
    law = float(np.sum(ph.gearing_loss_W(T_out, vbar / n, c.gearbox.eta)) * tr.dt_s)
    assert res.ledger["units"][-1]["gearing_J"] == pytest.approx(law, rel=0.01)


def test_hysteresis_loss_is_coulomb_over_the_wind_path(charged):
    _, res = charged
    wind = res.trace.qpos[:, joint_dof(build_model(catalog.REFERENCE_SPECTA),
                                       names.drum("unit1"))]  # fmt: skip
    path = float(np.sum(np.abs(np.diff(wind))))
    h = res.ledger["units"][0]["hysteresis_J"]
    assert h == pytest.approx(0.1 * catalog.SR89.T_spring * path, rel=0.01)


def test_lossless_gearboxes_leave_only_joule_friction_and_damping():
    d = catalog.REFERENCE_SPECTA
    for path in ("unit2.gearbox.eta", "continuous.gearbox.eta", "output_gearbox.eta"):
        d = with_override(d, path, 1.0)
    res = rollout(hand_solution({"unit1": "DDDDDDDD"}, design=d))
    t = res.ledger["totals"]
    assert t["gearing_J"] == 0.0 and t["output_gearbox_J"] == 0.0
    assert res.ledger["residual_rel"] <= 0.005
    assert abs(res.summary["rel_diff"]) <= 0.03


def test_log_energy_is_the_integral_of_logged_power(charged):
    _, res = charged
    log = res.log
    for i, u in enumerate(res.ledger["units"]):
        assert log["energy_J"][-1, i] == pytest.approx(u["energy_J"], rel=1e-9, abs=1e-9)
    t, p = log["time_s"], log["power_W"][:, 0]
    approx = float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)))
    assert approx == pytest.approx(res.ledger["units"][0]["energy_J"], rel=0.02)

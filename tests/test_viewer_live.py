"""Live mode: charge a spring by hand, lock it, connect it, watch it lift the link."""

from __future__ import annotations

import numpy as np
import pytest
import viser

from specta_mj import catalog
from specta_mj.cli import main
from specta_mj.exceptions import LockStateError
from specta_mj.viewer.live import MODE_LABELS, LiveViewer
from specta_mj.viewer.livesim import LiveSim
from specta_mj.viewer.scene import CLUTCH_RGB, RATCHET_RGB

DESIGN = catalog.REFERENCE_SPECTA


def test_charge_lock_connect_lifts_the_link():
    sim = LiveSim(DESIGN)
    sim.set_mode("unit1", "C")
    sim.set_current("unit1", 6.0)
    sim.step(500)
    charged = sim.spring_wind_rad()[0]
    assert charged > 1.0, "the motor winds the spring while charging"
    # Locked: the pawl holds the wind with the motor off; the link stays down.
    sim.set_current("unit1", 0.0)
    sim.set_mode("unit1", "L")
    sim.step(500)
    assert sim.spring_wind_rad()[0] == pytest.approx(charged, abs=1e-3)
    link0 = sim.data.qpos[sim.link_qpos]
    assert abs(link0) < 1e-3
    # Connected: the spring drives the output axis and lifts the link; the drum unwinds
    # n_out times the link's angle (spec: d theta / dt = -n_out w_out through the belt).
    sim.set_mode("unit1", "D")
    sim.step(1500)
    link = sim.data.qpos[sim.link_qpos]
    assert np.degrees(link) > 5.0
    unwound = charged - sim.spring_wind_rad()[0]
    assert unwound == pytest.approx(DESIGN.output_gearbox.n * link, rel=0.01)
    # The link's energy came out of the spring (nothing else is powered).
    assert sim.energy_J[1:].tolist() == [0.0, 0.0]


def test_charging_energy_balance_closes():
    """Electrical energy in = Joule + motor friction + rotor/drum kinetic + spring stored."""
    sim = LiveSim(DESIGN, model_cfg={"hysteresis": 0.0})
    sim.set_mode("unit1", "C")
    sim.set_current("unit1", 6.5)
    u = DESIGN.ct_units[0]
    dof = sim.motor_dofs[0]
    friction = 0.0
    for _ in range(400):
        w0 = sim.data.qvel[dof]
        sim.step(1)
        w_bar = 0.5 * (w0 + sim.data.qvel[dof])
        friction += sim.dt_s * u.motor.nu * w_bar**2
    w = sim.data.qvel[dof]
    drum_dof = sim.ix.units[0].drum_dof
    J = sim.model.dof_armature[dof] + sim.model.body_inertia[sim.model.dof_bodyid[dof], 1]
    J_drum = sim.model.body_inertia[sim.model.dof_bodyid[drum_dof], 1]
    kinetic = 0.5 * J * w**2 + 0.5 * J_drum * sim.data.qvel[drum_dof] ** 2
    stored = sim.spring_energy_J()[0]
    e_in = sim.energy_J[0] - sim.joule_J[0]
    assert stored > 0.1
    assert e_in == pytest.approx(stored + kinetic + friction, rel=0.005)


def test_forbidden_and_unknown_inputs_are_refused():
    sim = LiveSim(DESIGN)
    with pytest.raises(LockStateError, match="mode 'X' is unknown; allowed L, C, D"):
        sim.set_mode("unit1", "X")
    with pytest.raises(LockStateError, match="'unit3' is not a CT unit"):
        sim.set_mode("unit3", "C")


def test_hold_keeps_the_link_at_its_target():
    sim = LiveSim(DESIGN)
    sim.hold_link, sim.link_target_rad = True, np.radians(30.0)
    sim.step(4000)
    # PD with gravity feed-forward: the steady error is the output gearbox's loss only.
    assert np.degrees(sim.data.qpos[sim.link_qpos]) == pytest.approx(30.0, abs=3.0)


def test_gui_offers_only_allowed_states_and_resets():
    server = viser.ViserServer(port=0, verbose=False)
    try:
        sim = LiveSim(DESIGN)
        live = LiveViewer(server, sim)
        dd = live.mode_inputs["unit1"]
        assert set(dd.options) == set(MODE_LABELS.values()) and len(dd.options) == 3
        dd.value = MODE_LABELS["C"]
        assert sim.locks.lock_array()[0].tolist() == [1, 1, 0]
        assert np.asarray(live.scene.clutches.batched_colors)[0].tolist() == list(CLUTCH_RGB)
        live.current_inputs["unit1"].value = 5.0
        live.advance(0.2)
        live.render()  # the panels follow at most 10 times a second; force them now
        assert sim.spring_wind_rad()[0] > 0.0
        assert "CHARGING" in live.status.content and "unit1" in live.ledger.content
        t, *currents = live.charts.handles[0].data
        assert len(t) >= 2 and currents[0][-1] == pytest.approx(sim.current_A[0])
        live.reset()
        assert live.charts.t == [0.0]  # the reset state, drawn once
        assert sim.time_s == 0.0 and sim.locks.lock_array().tolist() == [[0, 0, 0]] * 2
        assert sim.current_cmd_A.tolist() == [0.0, 0.0, 0.0]
        assert np.asarray(live.scene.pawls.batched_colors)[0].tolist() == list(RATCHET_RGB)
    finally:
        server.stop()


def test_live_cli_refuses_a_bad_design(capsys, tmp_path):
    assert main(["view", "--live", "--design", "nonesuch"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("specta: error: ") and err.count("\n") == 1
    assert main(["view", "--live", "--design", "stiff-reference"]) == 2
    assert "a SPECTA design (not a stiff one)" in capsys.readouterr().err


def test_driver_limits_hold_current_and_voltage():
    sim = LiveSim(DESIGN)
    sim.set_mode("unit2", "C")
    sim.set_current("unit2", 100.0)  # far beyond I_nom: the driver clips
    motor = DESIGN.ct_units[1].motor
    peak_U = peak_I = 0.0
    for _ in range(100):
        sim.step(10)
        peak_U = max(peak_U, abs(sim.voltage_V[1]))
        peak_I = max(peak_I, abs(sim.current_A[1]))
    assert peak_I <= motor.I_nom + 1e-9
    # One step of lag between the speed the limit used and the speed at the step's end.
    assert peak_U <= motor.U_max * 1.02

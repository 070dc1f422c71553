"""Lock states in the running model: rules, offset reset, one-way ratchet, safety stop."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from specta_mj import catalog, names
from specta_mj.exceptions import LockStateError
from specta_mj.locks import LockSwitch, check_lock_state, reset_all_offsets
from specta_mj.mjcf import build_model, joint_dof

DESIGN = catalog.REFERENCE_SPECTA


def _setup(wind: float = 10.0):
    m = build_model(DESIGN)
    d = mujoco.MjData(m)
    for u in DESIGN.ct_units:
        d.qpos[joint_dof(m, names.drum(u.name))] = wind
    reset_all_offsets(m, d)
    return m, d, LockSwitch(m, d, DESIGN)


@pytest.mark.parametrize("psi, lam, gamma", list(itertools.product((0, 1), repeat=3)))
def test_only_the_three_lock_states_of_the_spec_are_allowed(psi, lam, gamma):
    allowed = {(0, 0, 0): "L", (1, 1, 0): "C", (0, 1, 1): "D"}
    if (psi, lam, gamma) in allowed:
        assert check_lock_state("unit1", psi, lam, gamma) == allowed[(psi, lam, gamma)]
    else:
        with pytest.raises(LockStateError, match=rf"unit1: \(psi, lambda, gamma\) = "
                           rf"\({psi}, {lam}, {gamma}\) is forbidden"):  # fmt: skip
            check_lock_state("unit1", psi, lam, gamma)


def test_forbidden_messages_name_the_rule():
    with pytest.raises(LockStateError, match="the ratchet may not block an engaged clutch"):
        check_lock_state("unit2", 1, 0, 0)
    with pytest.raises(LockStateError, match="the motor may not drive the output through"):
        check_lock_state("unit2", 1, 1, 1)
    with pytest.raises(LockStateError, match="lets the spring unwind uncontrolled"):
        check_lock_state("unit2", 0, 1, 0)


def test_unknown_mode_and_unit_are_refused_before_anything_changes():
    m, d, locks = _setup()
    locks.apply_all({"unit1": "L", "unit2": "L"})
    before = d.eq_active.copy()
    with pytest.raises(LockStateError, match="unit2: mode 'X' is unknown; allowed L, C, D"):
        locks.apply_all({"unit1": "D", "unit2": "X"})
    np.testing.assert_array_equal(d.eq_active, before)
    with pytest.raises(LockStateError, match="unit 'unit9' is not a CT unit"):
        locks.apply_all({"unit9": "L"})


def _run(m, d, steps: int, torque: dict[str, float] | None = None) -> None:
    for _ in range(steps):
        d.qfrc_applied[:] = 0
        for joint, tau in (torque or {}).items():
            d.qfrc_applied[joint_dof(m, joint)] = tau
        mujoco.mj_step(m, d)


def test_engaging_after_slip_resets_the_offset_so_nothing_snaps_back():
    m, d, locks = _setup()
    locks.apply_all({"unit1": "C", "unit2": "L"})
    motor, drum = joint_dof(m, names.motor("unit1")), joint_dof(m, names.drum("unit1"))
    _run(m, d, 200, {names.motor("unit1"): 0.5})  # charge a little: drum follows the motor
    locks.apply_all({"unit1": "L"})  # psi opens, the ratchet holds the drum
    _run(m, d, 300, {names.motor("unit1"): 0.2})  # motor runs on alone: 'slip' across psi
    assert d.qpos[motor] - d.qpos[drum] > 1.0
    d.qvel[motor] = 0.0
    wind = d.qpos[drum]
    locks.apply_all({"unit1": "C"})
    # The motor holds the spring (direct drive: 0.3 N m); the drum must stay where it was.
    _run(m, d, 50, {names.motor("unit1"): catalog.SR89.T_spring})
    # Without the offset reset the drum would be dragged to the motor's angle (> 1 rad).
    assert abs(d.qpos[drum] - wind) < 1e-5


def test_ratchet_blocks_unwinding_and_lets_the_drum_wind():
    m, d, locks = _setup(wind=10.0)
    locks.apply_all({"unit1": "L", "unit2": "L"})
    drum = names.drum("unit1")
    _run(m, d, 2000)  # the spring pulls towards unwinding for 2 s
    assert abs(d.qpos[joint_dof(m, drum)] - 10.0) < 1e-5
    _run(m, d, 300, {drum: 0.6})  # pushing it the winding way: it winds (pawl clicks)
    locks.advance_ratchets()  # the pawl falls into the next tooth
    wound = d.qpos[joint_dof(m, drum)]
    assert wound > 10.5
    _run(m, d, 1000)  # released: the spring pulls back, the pawl holds at the new angle
    assert abs(d.qpos[joint_dof(m, drum)] - wound) < 1e-2


def test_spring_is_never_driven_past_fully_unwound():
    m, d, locks = _setup(wind=0.3)
    locks.apply_all({"unit1": "D", "unit2": "L"})
    # The continuous unit turns the output axis the way that unwinds unit1's spring.
    _run(m, d, 3000, {names.motor("unit3"): 2e-3})
    axis = d.qpos[joint_dof(m, names.OUTPUT_AXIS)]
    assert axis > 0.0
    assert d.qpos[joint_dof(m, names.drum("unit1"))] > -1e-4


def test_suppressed_engagement_leaves_the_clutch_open():
    m = build_model(DESIGN)
    d = mujoco.MjData(m)
    locks = LockSwitch(m, d, DESIGN, suppress=("unit1/gamma",))
    locks.apply_all({"unit1": "D", "unit2": "D"})
    eq = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, "unit1/gamma")
    eq2 = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, "unit2/gamma")
    assert d.eq_active[eq] == 0 and d.eq_active[eq2] == 1
    with pytest.raises(LockStateError, match="suppress: 'unit1/belt' is not a clutch"):
        LockSwitch(m, d, DESIGN, suppress=("unit1/belt",))

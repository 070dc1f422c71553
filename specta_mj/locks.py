"""Lock states of the CT units in the running model: rules, switching, offsets, ratchet.

Spec section 1: per CT unit only (psi, lambda, gamma) = (0,0,0) locked, (1,1,0) charging and
(0,1,1) connected are allowed. In the model

* ``psi`` and ``gamma`` are joint equalities switched through ``data.eq_active``. Engaging
  one resets its offset ``eq_data[e, 0]`` so the constraint holds at the present angles:
  nothing snaps back after the clutch slipped or was open.
* ``lambda`` (the ratchet) is the lower limit of the drum joint, moved at run time: locked,
  the limit sits at the present wind angle, so the pawl blocks unwinding but lets the drum
  wind (a one-way lock, like the real pawl); open, the limit returns to 0, the safety stop
  at fully unwound. The upper limit is the spring's full length.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from specta_mj import names
from specta_mj.design import SpectaDesign
from specta_mj.exceptions import LockStateError
from specta_mj.mjcf import element_id, joint_dof
from specta_mj.solution import MODE_LOCKS

ALLOWED = {locks: mode for mode, locks in MODE_LOCKS.items()}
"""(psi, lambda, gamma) -> mode letter, for the three allowed states."""


def check_lock_state(unit: str, psi: int, lam: int, gamma: int) -> str:
    """Mode letter of an allowed lock state.

    Raises:
        LockStateError: a forbidden combination, named with the rule it breaks.
    """
    key = (int(psi), int(lam), int(gamma))
    if key in ALLOWED:
        return ALLOWED[key]
    if (1 - lam) * psi or (1 - lam) * gamma:
        why = "the ratchet may not block an engaged clutch ((1-lambda) psi = (1-lambda) gamma = 0)"
    elif psi * lam * gamma:
        why = "the motor may not drive the output through the spring (psi lambda gamma = 0)"
    else:
        why = "an open ratchet with both clutches open lets the spring unwind uncontrolled"
    raise LockStateError(
        f"{unit}: (psi, lambda, gamma) = {key} is forbidden: {why}; allowed "
        "(0,0,0) locked, (1,1,0) charging, (0,1,1) connected"
    )


def mode_locks(unit: str, mode: str) -> tuple[int, int, int]:
    """(psi, lambda, gamma) of a mode letter (raises LockStateError for another letter)."""
    if mode not in MODE_LOCKS:
        raise LockStateError(f"{unit}: mode {mode!r} is unknown; allowed L, C, D")
    return MODE_LOCKS[mode]


@dataclass(frozen=True)
class _UnitIds:
    psi: int
    gamma: int
    drum_joint: int
    drum_dof: int
    motor_dof: int
    pulley_dof: int


class LockSwitch:
    """Applies lock states of every CT unit to a model and its data.

    Args:
        model, data: The compiled SPECTA model (from :mod:`specta_mj.mjcf`) and its data.
        design: The design the model was built from (unit names, spring lengths).
        suppress: Equality names whose engagement fails (fault injection for tests and
            studies: the command is valid, the clutch does not close).
    """

    def __init__(self, model, data, design: SpectaDesign, suppress: tuple[str, ...] = ()):
        self.model, self.data, self.design = model, data, design
        eq = mujoco.mjtObj.mjOBJ_EQUALITY
        self.units = [u.name for u in design.ct_units]
        self._ids = {}
        for u in design.ct_units:
            j = element_id(model, mujoco.mjtObj.mjOBJ_JOINT, names.drum(u.name))
            self._ids[u.name] = _UnitIds(
                psi=element_id(model, eq, names.psi(u.name)),
                gamma=element_id(model, eq, names.gamma(u.name)),
                drum_joint=j,
                drum_dof=int(model.jnt_dofadr[j]),
                motor_dof=joint_dof(model, names.motor(u.name)),
                pulley_dof=joint_dof(model, names.pulley(u.name)),
            )
        known = {names.psi(u) for u in self.units} | {names.gamma(u) for u in self.units}
        for s in suppress:
            if s not in known:
                raise LockStateError(f"suppress: {s!r} is not a clutch; allowed {sorted(known)}")
        self._suppressed = {element_id(model, eq, s) for s in suppress}
        self.state = {u: (-1, -1, -1) for u in self.units}
        self._locked: list[tuple[int, int]] = []

    def reset_offset(self, eq_id: int) -> None:
        """Set the offset of joint equality ``eq_id`` so that it holds at the present qpos."""
        m, d = self.model, self.data
        j1, j2 = m.eq_obj1id[eq_id], m.eq_obj2id[eq_id]
        q1 = d.qpos[m.jnt_qposadr[j1]] - m.qpos0[m.jnt_qposadr[j1]]
        q2 = d.qpos[m.jnt_qposadr[j2]] - m.qpos0[m.jnt_qposadr[j2]]
        m.eq_data[eq_id, 0] = q1 - m.eq_data[eq_id, 1] * q2

    def engage(self, eq_id: int) -> None:
        """Activate an equality with its offset reset (unless its engagement is suppressed)."""
        if eq_id in self._suppressed:
            return
        if not self.data.eq_active[eq_id]:
            self.reset_offset(eq_id)
        self.data.eq_active[eq_id] = 1

    def apply(self, unit: str, mode: str) -> None:
        """Switch one CT unit to a mode letter, checking the lock-state rules."""
        psi, lam, gamma = mode_locks(unit, mode)
        check_lock_state(unit, psi, lam, gamma)
        ids = self._ids[unit]
        d, m = self.data, self.model
        for eq_id, on in ((ids.psi, psi), (ids.gamma, gamma)):
            if on:
                self.engage(eq_id)
            else:
                d.eq_active[eq_id] = 0
        wind = float(d.qpos[m.jnt_qposadr[ids.drum_joint]])
        m.jnt_range[ids.drum_joint, 0] = max(0.0, wind) if lam == 0 else 0.0
        self.state[unit] = (psi, lam, gamma)
        self._locked = [
            (self._ids[u].drum_joint, int(m.jnt_qposadr[self._ids[u].drum_joint]))
            for u, st in self.state.items()
            if st[1] == 0
        ]

    def apply_all(self, modes: dict[str, str]) -> None:
        """Switch several units (all rules are checked before anything changes)."""
        for unit, mode in modes.items():
            if unit not in self._ids:
                raise LockStateError(f"unit {unit!r} is not a CT unit; allowed {self.units}")
            check_lock_state(unit, *mode_locks(unit, mode))
        for unit, mode in modes.items():
            self.apply(unit, mode)

    def advance_ratchets(self) -> None:
        """Let each locked pawl catch up with a drum that was wound further while locked.

        The pawl lets the drum wind; without this the limit would stay where the unit was
        locked and the drum could unwind back to it. Called every few steps (the teeth are
        modelled as continuous).
        """
        m, d = self.model, self.data
        for j, q in self._locked:
            wind = d.qpos[q]
            if wind > m.jnt_range[j, 0]:
                m.jnt_range[j, 0] = wind

    def lock_array(self) -> np.ndarray:
        """(n_ct, 3) int array of the present (psi, lambda, gamma)."""
        return np.array([self.state[u] for u in self.units], dtype=np.int8).reshape(-1, 3)

    def unit_ids(self, unit: str) -> _UnitIds:
        """Model ids (equalities, drum joint, dofs) of one CT unit."""
        return self._ids[unit]


def reset_all_offsets(model, data) -> None:
    """Make every joint equality hold at the present qpos (used once at the start)."""
    for e in range(model.neq):
        if model.eq_type[e] == mujoco.mjtEq.mjEQ_JOINT and model.eq_obj2id[e] >= 0:
            j1, j2 = model.eq_obj1id[e], model.eq_obj2id[e]
            q1 = data.qpos[model.jnt_qposadr[j1]] - model.qpos0[model.jnt_qposadr[j1]]
            q2 = data.qpos[model.jnt_qposadr[j2]] - model.qpos0[model.jnt_qposadr[j2]]
            model.eq_data[e, 0] = q1 - model.eq_data[e, 1] * q2

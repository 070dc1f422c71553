"""The live co-simulation: a SPECTA model stepped on demand with user lock states and currents.

The simulation is :mod:`specta_mj.cosim`'s, stepped one ``mj_step`` at a time: the same
model (:func:`specta_mj.mjcf.build_spec`), the same lock switching
(:class:`specta_mj.locks.LockSwitch`), the same gearbox-efficiency torques (from
``cosim._gearboxes``, i.e. :func:`specta_mj.physics.efficiency_factor`) and driver limits
(``|I| <= I_nom``, ``|U| <= U_max`` at the present speed). The live ledger integrates, per
unit, the electrical energy ``h I (R I + k_t w_bar)`` and the Joule loss ``h R I^2`` as
:mod:`specta_mj.ledger` does. The GUI around it is :mod:`specta_mj.viewer.live`.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import mujoco
import numpy as np

from specta_mj import cosim, names
from specta_mj import physics as ph
from specta_mj.design import SpectaDesign
from specta_mj.exceptions import ConfigError, SimulationDivergedError
from specta_mj.locks import LockSwitch, reset_all_offsets
from specta_mj.mjcf import joint_dof
from specta_mj.parts import LoadCfg
from specta_mj.viewer.source import model_for


@dataclass(frozen=True, kw_only=True)
class HoldCfg:
    """PD that holds the link angle with the continuous unit (our choice of gains)."""

    kp_N_m_rad: float = 60.0
    """Link stiffness of the hold [N m/rad]."""
    kd_N_m_s_rad: float = 8.0
    """Link damping of the hold [N m s/rad]."""

    def __post_init__(self) -> None:
        for f in ("kp_N_m_rad", "kd_N_m_s_rad"):
            if not getattr(self, f) >= 0:
                raise ConfigError(f, getattr(self, f), ">= 0")


class LiveSim:
    """A SPECTA model stepped on demand with user lock states and currents.

    Args:
        design: The SPECTA build.
        load: The link; default the reference pendulum.
        hold: Gains of the continuous unit's angle hold.
        model_cfg: :class:`specta_mj.mjcf.ModelCfg` fields, e.g. ``{"hysteresis": 0.0}``.
    """

    def __init__(
        self,
        design: SpectaDesign,
        load: LoadCfg | None = None,
        hold: HoldCfg | None = None,
        model_cfg: dict | None = None,
    ) -> None:
        if not isinstance(design, SpectaDesign):
            raise ConfigError("--design", design.name, "a SPECTA design (not a stiff one)")
        self.design, self.load, self.hold = design, load or LoadCfg(), hold or HoldCfg()
        self.model = model_for(design, self.load, model_cfg)
        self.data = mujoco.MjData(self.model)
        self.ix = cosim._index(self.model, design, self.load)
        self.gearboxes = cosim._gearboxes(design, self.ix)
        self.units = [*design.ct_units, design.continuous]
        self.motor_dofs = np.array([u.motor_dof for u in self.ix.units])
        self.motor_acts = np.array([u.motor_act for u in self.ix.units])
        self.link_dof = joint_dof(self.model, names.LINK)
        self.link_qpos = int(self.model.jnt_qposadr[self.model.joint(names.LINK).id])
        self.drum_qpos = np.array(
            [
                self.model.jnt_qposadr[self.model.joint(names.drum(u.name)).id]
                for u in design.ct_units
            ],
            dtype=int,
        )
        self.n_q = design.continuous.gearbox.n * design.output_gearbox.n
        """Continuous motor speed per link speed [-]."""
        self.lock = threading.RLock()
        self.reset()

    @property
    def dt_s(self) -> float:
        """Simulation step [s]."""
        return float(self.model.opt.timestep)

    def reset(self) -> None:
        """At rest, link hanging, springs unwound, every unit locked, currents zero."""
        with self.lock:
            m, d = self.model, self.data
            mujoco.mj_resetData(m, d)
            self.locks = LockSwitch(m, d, self.design)
            for u in self.design.ct_units:
                m.jnt_range[m.joint(names.drum(u.name)).id] = (0.0, u.spring.full_rad)
            reset_all_offsets(m, d)
            m.actuator_biasprm[self.motor_acts, :3] = 0.0  # pure current drive
            self.locks.apply_all({u.name: "L" for u in self.design.ct_units})
            self.current_cmd_A = np.zeros(len(self.units))
            self.hold_link = False
            self.link_target_rad = 0.0
            self.energy_J = np.zeros(len(self.units))
            self.joule_J = np.zeros(len(self.units))
            self.current_A = np.zeros(len(self.units))
            self.voltage_V = np.zeros(len(self.units))
            mujoco.mj_forward(m, d)

    def set_mode(self, unit: str, mode: str) -> None:
        """Switch a CT unit to ``L``, ``C`` or ``D`` (raises LockStateError otherwise)."""
        with self.lock:
            self.locks.apply_all({unit: mode})

    def set_current(self, unit: str, current_A: float) -> None:
        """Command a unit's motor current [A]; clipped to the driver's limits when stepping."""
        names_ = [u.name for u in self.units]
        if unit not in names_:
            raise ConfigError("unit", unit, "one of " + ", ".join(names_))
        with self.lock:
            self.current_cmd_A[names_.index(unit)] = float(current_A)

    def _currents(self) -> np.ndarray:
        I = self.current_cmd_A.copy()
        if self.hold_link:
            # T_link = kp (theta_ref - theta) - kd w + MgL sin(theta_ref), sent through the
            # continuous unit's gearbox and the output gearbox (efficiencies ignored).
            th = self.data.qpos[self.link_qpos]
            w = self.data.qvel[self.link_dof]
            T = (
                self.hold.kp_N_m_rad * (self.link_target_rad - th)
                - self.hold.kd_N_m_s_rad * w
                + self.load.MgL * np.sin(self.link_target_rad)
            )
            I[-1] = T / (self.n_q * self.design.continuous.motor.k_t)
        # The driver's limits: |I| <= I_nom and |U| <= U_max at the present speed, i.e.
        # (-U_max - k_t w) / R <= I <= (U_max - k_t w) / R (as cosim.rollout narrows them).
        w = self.data.qvel[self.motor_dofs]
        hi = np.array([min(u.motor.I_nom, (u.motor.U_max - u.motor.k_t * wi) / u.motor.R)
                       for u, wi in zip(self.units, w, strict=True)])  # fmt: skip
        lo = np.array([max(-u.motor.I_nom, (-u.motor.U_max - u.motor.k_t * wi) / u.motor.R)
                       for u, wi in zip(self.units, w, strict=True)])  # fmt: skip
        return np.clip(I, np.minimum(lo, hi), hi)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` simulation steps, integrating the live ledger."""
        with self.lock:
            m, d = self.model, self.data
            qfc, qv, qa = d.qfrc_constraint, d.qvel, d.qfrc_applied
            kt = np.array([u.motor.k_t for u in self.units])
            for _ in range(n):
                I = self._currents()
                d.ctrl[self.motor_acts] = I
                for src, app, c, kf, kb in self.gearboxes:  # as in cosim.rollout
                    T = c * qfc[src]
                    qa[app] = T * (kf if T * qv[app] >= 0.0 else kb)
                w0 = qv[self.motor_dofs].copy()
                mujoco.mj_step(m, d)
                if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
                    self.reset()
                    raise SimulationDivergedError("the live simulation diverged and was reset")
                I_applied = d.actuator_force[self.motor_acts] / kt
                w_bar = 0.5 * (w0 + qv[self.motor_dofs])
                for i, u in enumerate(self.units):
                    U = ph.motor_voltage(u.motor, I_applied[i], w_bar[i])
                    self.energy_J[i] += self.dt_s * I_applied[i] * U
                    self.joule_J[i] += self.dt_s * ph.joule_loss_W(u.motor, I_applied[i])
                    self.voltage_V[i] = U
                self.current_A = I_applied

    @property
    def time_s(self) -> float:
        """Simulation time [s]."""
        return float(self.data.time)

    def spring_wind_rad(self) -> np.ndarray:
        """(n_ct,) present wind angle of each spring [rad]."""
        return self.data.qpos[self.drum_qpos].copy()

    def spring_energy_J(self) -> np.ndarray:
        """(n_ct,) energy stored in each spring, rising region included [J]."""
        return np.array(
            [
                float(ph.spring_stored_energy_J(u.spring, w, rising_region=True))
                for u, w in zip(self.design.ct_units, self.spring_wind_rad(), strict=True)
            ]
        )

    def link_energy_J(self) -> tuple[float, float]:
        """(potential ``MgL (1 - cos theta)``, kinetic ``J_out w^2 / 2``) of the link [J]."""
        th = float(self.data.qpos[self.link_qpos])
        w = float(self.data.qvel[self.link_dof])
        return self.load.MgL * (1.0 - np.cos(th)), 0.5 * self.load.J_out * w * w

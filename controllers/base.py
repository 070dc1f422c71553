"""The controller interface of the co-simulation."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from specta_mj.exceptions import ConfigError
from specta_mj.mjcf import ModelCfg
from specta_mj.solution import Solution


@dataclass(frozen=True, kw_only=True)
class MotorPlan:
    """One motor driver over the rollout, sampled at the simulation steps.

    The driver's current is ``I = I_ff + (kp (theta_ref - theta) + kv (w_ref - w)) / k_t``,
    limited to ``|I| <= I_nom`` and to what the supply voltage allows at the present speed.
    """

    current_ff_A: np.ndarray
    """Feedforward current per step [A], shape (n_steps,)."""
    angle_ref_rad: np.ndarray | None = None
    """Reference rotor angle per step [rad]; None: pure current control."""
    speed_ref_rad_s: np.ndarray | None = None
    """Reference rotor speed per step [rad/s]; None: pure current control."""
    kp_N_m_rad: float = 0.0
    """Proportional gain at the motor shaft [N m/rad]."""
    kv_N_m_s_rad: float = 0.0
    """Derivative gain at the motor shaft [N m s/rad]."""

    def __post_init__(self) -> None:
        if (self.angle_ref_rad is None) != (self.speed_ref_rad_s is None):
            raise ConfigError("angle_ref_rad/speed_ref_rad_s", None, "both given or both None")
        if self.angle_ref_rad is None and (self.kp_N_m_rad or self.kv_N_m_s_rad):
            raise ConfigError("kp_N_m_rad", self.kp_N_m_rad, "0 without a reference")
        if self.kp_N_m_rad < 0 or self.kv_N_m_s_rad < 0:
            raise ConfigError("kp_N_m_rad/kv_N_m_s_rad", self.kp_N_m_rad, ">= 0")


@dataclass(frozen=True, kw_only=True)
class ControlPlan:
    """Everything the co-simulation needs from a controller."""

    motors: dict[str, MotorPlan]
    """Driver of every unit's motor, by unit name."""
    switch_times_s: np.ndarray
    """Times of the lock commands [s], ascending; the first is the initial state (t = 0)."""
    switch_modes: list[dict[str, str]]
    """Mode letter per CT unit commanded at each switch time (``L``, ``C`` or ``D``)."""

    def __post_init__(self) -> None:
        if len(self.switch_times_s) != len(self.switch_modes):
            raise ConfigError(
                "switch_modes", len(self.switch_modes), f"{len(self.switch_times_s)} entries"
            )
        if len(self.switch_times_s) and np.any(np.diff(self.switch_times_s) < 0):
            raise ConfigError("switch_times_s", self.switch_times_s, "ascending times")


@dataclass(frozen=True)
class ControlContext:
    """What a controller may use to plan: the solution, the step times, the model's data."""

    solution: Solution
    t_steps_s: np.ndarray
    """Start time of every simulation step [s], shape (n_steps,)."""
    model_cfg: ModelCfg


class Controller(ABC):
    """A control law: plans motor drivers and lock commands for one rollout."""

    name: str = "controller"

    @abstractmethod
    def plan(self, ctx: ControlContext) -> ControlPlan:
        """The plan for the rollout of ``ctx.solution``."""

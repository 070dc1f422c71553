"""Parts of a SPECTA build: motors, gearboxes, constant-torque springs and the load.

Every part is a frozen, keyword-only dataclass validated in ``__post_init__``; a bad value
raises :class:`~specta_mj.exceptions.ConfigError` naming the field. Data come from spec
section 4 (see :mod:`specta_mj.catalog`). SI units throughout: rad, rad/s, N m, A, V, ohm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from specta_mj import validate as v

RPM = 2 * math.pi / 60
"""One revolution per minute in rad/s."""
TURN = 2 * math.pi
"""One turn in rad."""


@dataclass(frozen=True, kw_only=True)
class MotorCfg:
    """A DC (brushless) motor, current driven: ``U = R I + k_t w``, torque ``k_t I``."""

    name: str
    J_m: float
    """Rotor inertia [kg m^2]."""
    nu: float
    """Viscous friction coefficient [N m s/rad]."""
    k_t: float
    """Torque (and back-EMF) constant [N m/A]."""
    R: float
    """Terminal resistance [ohm]."""
    U_max: float
    """Supply voltage limit [V]."""
    I_nom: float
    """Nominal (continuous) current, used as the current bound [A]."""
    T_nom: float
    """Nominal torque [N m] (data sheet; informational, ``k_t I_nom`` is what binds)."""
    w_max: float
    """Maximum speed [rad/s]."""

    def __post_init__(self) -> None:
        for f in ("J_m", "k_t", "R", "U_max", "I_nom", "T_nom", "w_max"):
            v.positive(f, getattr(self, f))
        v.non_negative("nu", self.nu)


@dataclass(frozen=True, kw_only=True)
class GearboxCfg:
    """A gearbox of ratio ``n`` (motor speed = n x output speed) and maximum efficiency ``eta``.

    It dissipates the fraction ``1 - eta`` of the power entering it, from either side
    (see :func:`specta_mj.physics.efficiency_factor`).
    """

    name: str
    n: float
    """Reduction ratio (motor side / output side) [-]."""
    eta: float
    """Maximum efficiency, in (0, 1] [-]."""
    J_gb: float = 0.0
    """Gearbox inertia reflected to the motor side [kg m^2]."""
    T_max: float = math.inf
    """Maximum output torque [N m]; inf for no limit."""

    def __post_init__(self) -> None:
        v.positive("n", self.n)
        v.efficiency("eta", self.eta)
        v.non_negative("J_gb", self.J_gb)
        v.positive_or_inf("T_max", self.T_max)


DIRECT_DRIVE = GearboxCfg(name="direct", n=1.0, eta=1.0)
"""No gearbox: ratio 1, lossless."""


@dataclass(frozen=True, kw_only=True)
class SpringCfg:
    """A constant-torque spring on a drum; wind angle 0 is fully unwound.

    Torque rises linearly from 0 over the first ``rising_turns`` (the rising region; linear is
    our assumption, the spec gives no shape) and is ``T_spring`` up to ``full_turns``.
    """

    name: str
    T_spring: float
    """Nominal (flat-region) torque [N m]."""
    hysteresis: float = 0.10
    """Measured hysteresis as a fraction of ``T_spring`` [-] (data; the model option
    ``hysteresis`` of a solve decides what is applied)."""
    rising_turns: float = 1.25
    """Length of the rising region [turns]."""
    full_turns: float = 10.0
    """Usable length, fully wound [turns] (assumed 10 by the spec)."""

    def __post_init__(self) -> None:
        v.positive("T_spring", self.T_spring)
        v.in_range("hysteresis", self.hysteresis, 0.0, 0.99)
        v.non_negative("rising_turns", self.rising_turns)
        v.positive("full_turns", self.full_turns)
        if self.rising_turns >= self.full_turns:
            v.in_range("rising_turns", self.rising_turns, 0.0, self.full_turns)

    @property
    def rising_rad(self) -> float:
        """End of the rising region [rad]."""
        return self.rising_turns * TURN

    @property
    def full_rad(self) -> float:
        """Fully wound [rad]."""
        return self.full_turns * TURN


@dataclass(frozen=True, kw_only=True)
class OutputGearboxCfg:
    """The gearbox between the output axis and the link (Neugart PLFE064 on the bench)."""

    name: str = "PLFE064"
    n: float = 10.0
    """Ratio, output axis speed / link speed [-]."""
    eta: float = 0.9
    """Efficiency [-]; assumed 0.9 (the source gives none)."""

    def __post_init__(self) -> None:
        v.positive("n", self.n)
        v.efficiency("eta", self.eta)


@dataclass(frozen=True, kw_only=True)
class LoadCfg:
    """The pendulum link: ``T = J_out a + nu_out w + MgL sin(theta)``."""

    name: str = "pendulum"
    J_out: float = 0.38
    """Link inertia about its axis [kg m^2]."""
    nu_out: float = 0.02
    """Link viscous damping [N m s/rad]."""
    MgL: float = 15.0
    """Gravity torque amplitude [N m] (study range 10-20)."""

    def __post_init__(self) -> None:
        v.positive("J_out", self.J_out)
        v.non_negative("nu_out", self.nu_out)
        v.non_negative("MgL", self.MgL)

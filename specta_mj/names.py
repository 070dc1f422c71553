"""Names of every joint, equality, actuator and body in the MuJoCo model, defined once.

The builder (:mod:`specta_mj.mjcf`), the co-simulation, the rollout log and the viewer all
address model elements through these functions, so a name is spelled in one place only.

Per CT unit ``u`` (e.g. ``unit1``)::

    joints      u/motor  u/drum  u/pulley
    equalities  u/psi    (motor  = offset + n drum           input clutch)
                u/gamma  (pulley = offset - drum             output clutch)
                u/belt   (axis   = pulley                    1:1 belt, always engaged)
    actuators   u/motor  (motor current, N m = k_t I)   u/spring (constant-torque spring)
    bodies      u/motor  u/drum  u/pulley

The ratchet ``lambda`` of unit ``u`` is the lower limit of joint ``u/drum`` (one-way).

Continuous unit ``c``: joint, body and actuator ``c/motor``; equality ``c/gear``
(motor = offset + n axis). Shared: joints ``output_axis`` and ``link``, equality
``output_gearbox`` (axis = offset + n_out link), bodies of the same names. The stiff
model has ``stiff/motor`` (joint, body, actuator), ``link`` and equality ``stiff/gear``
(motor = offset + n link).
"""

from __future__ import annotations

OUTPUT_AXIS = "output_axis"
"""Joint and body of the output axis (speed ``n_out`` x link speed)."""
LINK = "link"
"""Joint and body of the pendulum link (angle 0 hanging down)."""
OUTPUT_GEARBOX = "output_gearbox"
"""Equality of the output gearbox: ``output_axis = offset + n_out link``."""
STIFF_UNIT = "stiff"
"""Unit name of the stiff actuator's motor."""
SPRING_MARKER = "wind_marker"
"""Suffix of the site on each drum that shows its rotation."""


def motor(unit: str) -> str:
    """Joint, body and actuator of a unit's motor rotor (gearbox input side)."""
    return f"{unit}/motor"


def drum(unit: str) -> str:
    """Joint and body of a CT unit's spring drum (angle = spring wind + offset)."""
    return f"{unit}/drum"


def pulley(unit: str) -> str:
    """Joint and body of a CT unit's belt pulley (on the drum's side of the belt)."""
    return f"{unit}/pulley"


def psi(unit: str) -> str:
    """Equality of the input clutch (motor gearbox -> drum)."""
    return f"{unit}/psi"


def gamma(unit: str) -> str:
    """Equality of the output clutch (drum -> belt pulley)."""
    return f"{unit}/gamma"


def belt(unit: str) -> str:
    """Equality of the 1:1 belt (pulley -> output axis); always active."""
    return f"{unit}/belt"


def gear(unit: str) -> str:
    """Equality of a rigid gearbox (continuous or stiff unit's motor -> its output)."""
    return f"{unit}/gear"


def spring(unit: str) -> str:
    """Actuator of a CT unit's constant-torque spring (acts on the drum joint)."""
    return f"{unit}/spring"


def ct_joints(unit: str) -> tuple[str, str, str]:
    """(motor, drum, pulley) joint names of a CT unit."""
    return motor(unit), drum(unit), pulley(unit)


def psi_disc(unit: str) -> str:
    """Geom of the input clutch's disc on the drum (drum side of psi)."""
    return f"{unit}/psi_disc"


def psi_disc_in(unit: str) -> str:
    """Geom of the input clutch's disc on the gearbox side of psi (static drawing)."""
    return f"{unit}/psi_disc_in"


def gamma_disc_in(unit: str) -> str:
    """Geom of the output clutch's disc on the drum (drum side of gamma)."""
    return f"{unit}/gamma_disc_in"


def gamma_disc_out(unit: str) -> str:
    """Geom of the output clutch's disc on the belt pulley (pulley side of gamma)."""
    return f"{unit}/gamma_disc_out"


def ratchet_pawl(unit: str) -> str:
    """Geom of the ratchet pawl next to the drum (static drawing)."""
    return f"{unit}/ratchet_pawl"

"""The catalog: every part of spec section 4, the reference SPECTA build and the stiff twin.

Parts are addressed by name from design files (``scenes/*.toml``).
"""

from __future__ import annotations

from specta_mj.design import ContinuousUnitCfg, CTUnitCfg, SpectaDesign, StiffDesign
from specta_mj.exceptions import UnknownNameError
from specta_mj.parts import (
    DIRECT_DRIVE,
    RPM,
    GearboxCfg,
    LoadCfg,
    MotorCfg,
    OutputGearboxCfg,
    SpringCfg,
)

EC4POLE22 = MotorCfg(
    name="EC-4pole22", J_m=9.1e-7, nu=1.7e-6, k_t=0.0135, R=0.341,
    U_max=24.0, I_nom=4.21, T_nom=54.6e-3, w_max=25_000 * RPM,
)  # fmt: skip
"""High-speed motor, Maxon EC-4pole 22, 120 W."""

EC60FLAT = MotorCfg(
    name="EC60flat", J_m=8.32e-5, nu=5.8e-5, k_t=0.0525, R=0.293,
    U_max=24.0, I_nom=9.28, T_nom=536e-3, w_max=6_000 * RPM,
)  # fmt: skip
"""High-torque motor, Maxon EC 60 flat, 200 W (no gearbox)."""

RE50 = MotorCfg(
    name="RE50", J_m=536e-7, nu=1.5e-5, k_t=0.0385, R=0.103,
    U_max=24.0, I_nom=10.8, T_nom=405e-3, w_max=9_500 * RPM,
)  # fmt: skip
"""Stiff comparison / load motor, Maxon RE 50, 200 W."""

GP22HP = GearboxCfg(name="GP22HP", n=109.0, eta=0.59, J_gb=0.4e-7, T_max=3.5)
"""Gearbox of the high-speed motor."""

GP62A = GearboxCfg(name="GP62A", n=139.0, eta=0.70, J_gb=102e-7, T_max=50.0)
"""Gearbox of the RE 50."""

SR89 = SpringCfg(name="CT0.3", T_spring=0.3, hysteresis=0.10, rising_turns=1.25, full_turns=10.0)
"""Constant-torque spring of the simulation, 0.3 N m (the built Ondrives SR89 gives 0.29)."""

SR89_BUILT = SpringCfg(name="SR89", T_spring=0.29, hysteresis=0.10)
"""The spring as built on the bench."""

PLFE064 = OutputGearboxCfg(name="PLFE064", n=10.0, eta=0.9)
"""Output gearbox (efficiency assumed 0.9)."""

PENDULUM = LoadCfg(name="pendulum", J_out=0.38, nu_out=0.02, MgL=15.0)
"""The reference pendulum link."""

MOTORS = {m.name: m for m in (EC4POLE22, EC60FLAT, RE50)}
GEARBOXES = {g.name: g for g in (GP22HP, GP62A, DIRECT_DRIVE)}
SPRINGS = {s.name: s for s in (SR89, SR89_BUILT)}
OUTPUT_GEARBOXES = {PLFE064.name: PLFE064}
LOADS = {PENDULUM.name: PENDULUM}

REFERENCE_SPECTA = SpectaDesign(
    name="specta-reference",
    ct_units=(
        CTUnitCfg(name="unit1", motor=EC60FLAT, gearbox=DIRECT_DRIVE, spring=SR89),
        CTUnitCfg(name="unit2", motor=EC4POLE22, gearbox=GP22HP, spring=SR89),
    ),
    continuous=ContinuousUnitCfg(name="unit3", motor=EC4POLE22, gearbox=GP22HP),
    output_gearbox=PLFE064,
)
"""The reference build of spec section 4 (units 1, 2: CT; unit 3: continuous)."""

STIFF_REFERENCE = StiffDesign(name="stiff-reference", motor=RE50, gearbox=GP62A)
"""The stiff equivalent: RE 50 + GP 62 A directly on the link."""

DESIGNS = {d.name: d for d in (REFERENCE_SPECTA, STIFF_REFERENCE)}


def _lookup(table: dict, kind: str, name: str):
    try:
        return table[name]
    except KeyError:
        raise UnknownNameError(kind, name, list(table)) from None


def motor(name: str) -> MotorCfg:
    """Catalog motor by name (raises UnknownNameError)."""
    return _lookup(MOTORS, "motor", name)


def gearbox(name: str) -> GearboxCfg:
    """Catalog gearbox by name (raises UnknownNameError)."""
    return _lookup(GEARBOXES, "gearbox", name)


def spring(name: str) -> SpringCfg:
    """Catalog spring by name (raises UnknownNameError)."""
    return _lookup(SPRINGS, "spring", name)


def design(name: str) -> SpectaDesign | StiffDesign:
    """Catalog design by name (raises UnknownNameError)."""
    return _lookup(DESIGNS, "design", name)

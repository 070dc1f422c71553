"""Designs: a SPECTA build (CT units + continuous unit + output gearbox) and its stiff twin."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field

from specta_mj import validate as v
from specta_mj.exceptions import ConfigError
from specta_mj.parts import DIRECT_DRIVE, GearboxCfg, MotorCfg, OutputGearboxCfg, SpringCfg


@dataclass(frozen=True, kw_only=True)
class CTUnitCfg:
    """A constant-torque unit: motor -> gearbox -> clutch psi -> spring drum (ratchet lambda)
    -> clutch gamma -> belt -> output axis."""

    name: str
    motor: MotorCfg
    gearbox: GearboxCfg = DIRECT_DRIVE
    spring: SpringCfg
    belt_ratio: float = 1.0
    """Belt ratio drum : output axis [-]; the spec's build is 1:1 (only 1 is supported)."""

    def __post_init__(self) -> None:
        if self.belt_ratio != 1.0:
            raise ConfigError("belt_ratio", self.belt_ratio, "1.0 (the 1:1 belt of the build)")

    @property
    def J_motor_side(self) -> float:
        """Rotor plus gearbox inertia on the motor shaft [kg m^2]."""
        return self.motor.J_m + self.gearbox.J_gb


@dataclass(frozen=True, kw_only=True)
class ContinuousUnitCfg:
    """The continuous unit: motor and gearbox rigidly on the output axis (psi = 1 always)."""

    name: str
    motor: MotorCfg
    gearbox: GearboxCfg = DIRECT_DRIVE

    @property
    def J_motor_side(self) -> float:
        """Rotor plus gearbox inertia on the motor shaft [kg m^2]."""
        return self.motor.J_m + self.gearbox.J_gb


@dataclass(frozen=True, kw_only=True)
class SpectaDesign:
    """A SPECTA build: ``q - 1`` CT units, one continuous unit, the output gearbox."""

    name: str
    ct_units: tuple[CTUnitCfg, ...]
    continuous: ContinuousUnitCfg
    output_gearbox: OutputGearboxCfg = field(default_factory=OutputGearboxCfg)

    def __post_init__(self) -> None:
        v.in_range("ct_units (count)", len(self.ct_units), 0, 6)
        names = [u.name for u in self.ct_units] + [self.continuous.name]
        if len(set(names)) != len(names):
            raise ConfigError("units.name", names, "unique unit names")

    @property
    def unit_names(self) -> list[str]:
        """Names of all units, CT units first, the continuous unit last."""
        return [u.name for u in self.ct_units] + [self.continuous.name]

    def fingerprint(self) -> str:
        """A short hash of every number in the design (used to match solutions to designs)."""
        return design_fingerprint(self)


@dataclass(frozen=True, kw_only=True)
class StiffDesign:
    """The stiff equivalent: one motor and gearbox acting directly on the link."""

    name: str
    motor: MotorCfg
    gearbox: GearboxCfg

    @property
    def J_motor_side(self) -> float:
        """Rotor plus gearbox inertia on the motor shaft [kg m^2]."""
        return self.motor.J_m + self.gearbox.J_gb

    def fingerprint(self) -> str:
        """A short hash of every number in the design."""
        return design_fingerprint(self)


def design_to_dict(design: SpectaDesign | StiffDesign) -> dict:
    """Plain-dict form of a design (all data inline), suitable for JSON."""
    d = asdict(design)
    d["kind"] = "specta" if isinstance(design, SpectaDesign) else "stiff"
    return d


def design_fingerprint(design: SpectaDesign | StiffDesign) -> str:
    """SHA-1 (12 hex digits) of the design's canonical JSON."""
    blob = json.dumps(design_to_dict(design), sort_keys=True, default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:12]

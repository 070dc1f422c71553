"""Energy results shared by the stiff baseline, the OCP and reports: one unit's ledger."""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True, kw_only=True)
class UnitEnergy:
    """Energies of one unit over the task [J] (spec 'loss decomposition').

    ``energy_J = joule_J + friction_J + gearing_J + kinetic_J + delivered_J`` closes for
    every unit: electrical energy in, losses, kinetic energy of the rotor, and the work
    delivered at the unit's gearbox output (into a spring, or onto the output axis).
    """

    name: str
    energy_J: float
    """Electrical energy ``int U I dt``; recuperation counts negative."""
    energy_no_regen_J: float
    """Electrical energy with recuperation clamped, ``int max(U I, 0) dt``."""
    joule_J: float
    """Copper loss ``int R I^2 dt``."""
    friction_J: float
    """Viscous motor friction ``int nu w^2 dt``."""
    gearing_J: float
    """Gearbox loss ``int T w (1/C - 1) dt``."""
    kinetic_J: float
    """Change of rotor kinetic energy ``int J w dw``."""
    delivered_J: float
    """Work delivered at the gearbox output ``int T w dt``."""

    @property
    def losses_J(self) -> float:
        """Joule + friction + gearing."""
        return self.joule_J + self.friction_J + self.gearing_J

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        return asdict(self)

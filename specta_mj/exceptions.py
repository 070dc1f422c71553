"""Domain exceptions of specta-mj.

Every exception carries a message meant for a person: it names the field, the value that was
given and what is allowed. The CLI prints ``str(exc)`` on one line and exits with code 2.
"""

from __future__ import annotations


class SpectaError(Exception):
    """Base class of every error specta-mj raises on purpose."""


class ConfigError(SpectaError, ValueError):
    """A design, part or task value is invalid.

    Args:
        field: Dotted path of the offending field, e.g. ``unit2.gearbox.eta``.
        value: The value that was given.
        allowed: What would have been accepted, e.g. ``"(0, 1]"``.
    """

    def __init__(self, field: str, value: object, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r} is invalid: allowed {allowed}")


class UnknownNameError(ConfigError):
    """A part, design or key name that the catalog or schema does not know."""

    def __init__(self, field: str, value: object, known: list[str] | tuple[str, ...]):
        super().__init__(field, value, "one of " + ", ".join(sorted(known)))


class TaskBeyondLimitsError(SpectaError):
    """The task asks for more than the actuator's data-sheet limits can give."""


class SolutionFormatError(SpectaError):
    """A solution or rollout-log file is missing, corrupt, of another version or design."""


class LockStateError(SpectaError, ValueError):
    """A forbidden combination of (psi, lambda, gamma) was requested (spec section 1)."""


class SimulationDivergedError(SpectaError):
    """The co-simulation produced NaN or violated a constraint beyond tolerance."""

"""Small validators shared by the configuration dataclasses (they raise ConfigError)."""

from __future__ import annotations

import math

from specta_mj.exceptions import ConfigError


def positive(field: str, value: float) -> None:
    """Require ``value > 0`` (and finite)."""
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise ConfigError(field, value, "a finite number > 0")


def non_negative(field: str, value: float) -> None:
    """Require ``value >= 0`` (and finite)."""
    if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
        raise ConfigError(field, value, "a finite number >= 0")


def positive_or_inf(field: str, value: float) -> None:
    """Require ``value > 0``; ``inf`` means 'no limit'."""
    if not (isinstance(value, int | float) and not math.isnan(value) and value > 0):
        raise ConfigError(field, value, "a number > 0 (inf for no limit)")


def efficiency(field: str, value: float) -> None:
    """Require an efficiency in (0, 1]."""
    if not (isinstance(value, int | float) and math.isfinite(value) and 0 < value <= 1):
        raise ConfigError(field, value, "(0, 1]")


def in_range(field: str, value: float, lo: float, hi: float, unit: str = "") -> None:
    """Require ``lo <= value <= hi``."""
    if not (isinstance(value, int | float) and math.isfinite(value) and lo <= value <= hi):
        raise ConfigError(field, value, f"[{lo:g}, {hi:g}]{' ' + unit if unit else ''}")

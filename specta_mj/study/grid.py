"""Sweep grids: value lists from the command line and their expansion into points.

A value list is ``START:STOP:STEP`` (inclusive of STOP when it lies on the grid, e.g.
``0:170:10`` is 18 values) or a comma list (``10,15,20``, ``EC60flat,EC-4pole22``). Design
parameters are addressed by dotted path (``unit2.gearbox.eta``) through
:func:`specta_mj.design_io.with_override`.

Every input error (malformed range, unknown path, a value a design or task refuses) is
raised here, before anything is computed, as a one-line :class:`ConfigError` naming it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from specta_mj.exceptions import ConfigError

MAX_VALUES = 10_000
"""Longest value list a single axis may expand to."""

RANGE_HELP = "START:STOP:STEP with STEP > 0 and STOP >= START (e.g. 0:170:10), or a comma list"


def _number(field: str, text: str, whole: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise ConfigError(field, whole, RANGE_HELP) from None
    if not math.isfinite(x):
        raise ConfigError(field, whole, RANGE_HELP + " of finite numbers")
    return x


def _tidy(x: float) -> float | int:
    """Round away float drift of ``start + i * step`` (12 significant digits)."""
    y = float(f"{x:.12g}")
    return int(y) if y.is_integer() and abs(y) < 2**53 else y


def parse_values(field: str, text: str, numeric: bool = True) -> tuple:
    """Parse a value list of the command line.

    Args:
        field: Name reported in errors (e.g. ``--theta-level``).
        text: ``START:STOP:STEP`` or ``a,b,c``.
        numeric: Require numbers; otherwise items that are not numbers stay strings.

    Returns:
        The values, in the order given (ranges ascending); whole numbers become ``int``.

    Raises:
        ConfigError: malformed text, naming ``field`` and the text.
    """
    text = str(text).strip()
    if not text:
        raise ConfigError(field, text, RANGE_HELP)
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ConfigError(field, text, RANGE_HELP)
        start, stop, step = (_number(field, p, text) for p in parts)
        if step <= 0 or stop < start:
            raise ConfigError(field, text, RANGE_HELP)
        count = math.floor((stop - start) / step + 1e-9) + 1
        if count > MAX_VALUES:
            raise ConfigError(field, text, f"at most {MAX_VALUES} values per axis")
        return tuple(_tidy(start + i * step) for i in range(count))
    items = [s.strip() for s in text.split(",")]
    if any(not s for s in items):
        raise ConfigError(field, text, RANGE_HELP)
    out = []
    for s in items:
        try:
            out.append(_tidy(_number(field, s, text)))
        except ConfigError:
            if numeric:
                raise
            out.append(s)
    if len(set(out)) != len(out):
        raise ConfigError(field, text, "distinct values")
    return tuple(out)


def parse_set(text: str) -> tuple[str, tuple]:
    """Parse one ``--set PATH=VALUES`` (values may be part names, e.g. ``unit1.motor=...``).

    Raises:
        ConfigError: no ``=``, an empty path, or malformed values.
    """
    path, sep, values = str(text).partition("=")
    path = path.strip()
    if not sep or not path or " " in path:
        raise ConfigError("--set", text, "PATH=VALUES, e.g. unit2.gearbox.eta=0.59:0.9:0.05")
    return path, parse_values(f"--set {path}", values, numeric=False)


@dataclass(frozen=True, kw_only=True)
class Axis:
    """One swept quantity: its column name in the results and its values."""

    name: str
    """Column name: ``theta_level_deg``, ``dtheta_deg``, ``MgL``, ``hysteresis``,
    ``design`` or a dotted design path."""
    values: tuple
    """The values, in sweep order."""

    def __post_init__(self) -> None:
        if not self.values:
            raise ConfigError(self.name, self.values, "at least one value")

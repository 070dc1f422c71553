"""Designs as TOML files and dicts, and dotted-path overrides (``unit2.gearbox.eta=0.7``).

Schema (``scenes/reference.toml`` is the worked example)::

    kind = "specta"                 # or "stiff"
    name = "my-build"
    base = "specta-reference"       # optional: start from a catalog design
    [output_gearbox]                # n, eta
    [[ct_units]]                    # name, motor, gearbox, spring
    [continuous]                    # name, motor, gearbox
    # stiff designs: motor, gearbox

A part is either a catalog name (``motor = "EC60flat"``) or a table of data, optionally on a
catalog part: ``gearbox = { base = "GP22HP", eta = 0.7 }``. Unknown keys are refused by name.
"""

from __future__ import annotations

import copy
import dataclasses
import tomllib
from pathlib import Path
from typing import Any

from specta_mj import catalog
from specta_mj.design import (
    ContinuousUnitCfg,
    CTUnitCfg,
    SpectaDesign,
    StiffDesign,
    design_to_dict,
)
from specta_mj.exceptions import ConfigError, UnknownNameError
from specta_mj.parts import GearboxCfg, MotorCfg, OutputGearboxCfg, SpringCfg

_PART_TABLES = {
    "motor": (MotorCfg, catalog.MOTORS),
    "gearbox": (GearboxCfg, catalog.GEARBOXES),
    "spring": (SpringCfg, catalog.SPRINGS),
    "output_gearbox": (OutputGearboxCfg, catalog.OUTPUT_GEARBOXES),
}


def _fields(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


def _check_keys(path: str, d: dict, allowed: list[str]) -> None:
    for key in d:
        if key not in allowed:
            raise UnknownNameError(f"{path}.{key}" if path else key, key, allowed)


def _build(cls, path: str, d: dict):
    """Construct ``cls(**d)``, re-raising ConfigError with the full dotted path."""
    try:
        return cls(**d)
    except ConfigError as e:
        raise ConfigError(f"{path}.{e.field}", e.value, e.allowed) from None
    except TypeError as e:  # missing required field
        raise ConfigError(path, d, f"all of {_fields(cls)} ({e})") from None


def _part(kind: str, path: str, value: Any):
    cls, table = _PART_TABLES[kind]
    if isinstance(value, cls):
        return value
    if isinstance(value, str):
        if value not in table:
            raise UnknownNameError(path, value, list(table))
        return table[value]
    if not isinstance(value, dict):
        raise ConfigError(path, value, f"a catalog {kind} name or a table")
    d = dict(value)
    base = d.pop("base", None)
    _check_keys(path, d, _fields(cls))
    if base is not None:
        if base not in table:
            raise UnknownNameError(f"{path}.base", base, list(table))
        merged = dataclasses.asdict(table[base])
        merged.update(d)
        if "name" not in d:
            merged["name"] = table[base].name if not d else f"{table[base].name}*"
        d = merged
    return _build(cls, path, d)


def _unit(cls, path: str, d: Any):
    if not isinstance(d, dict):
        raise ConfigError(path, d, "a table")
    allowed = _fields(cls)
    _check_keys(path, d, allowed)
    d = dict(d)
    for kind in ("motor", "gearbox", "spring"):
        if kind in d:
            d[kind] = _part(kind, f"{path}.{kind}", d[kind])
    return _build(cls, path, d)


def design_from_dict(d: dict, source: str = "design") -> SpectaDesign | StiffDesign:
    """Build a design from its dict form (TOML tables or :func:`design_to_dict` output).

    Raises:
        ConfigError: a value is invalid; UnknownNameError: a key or part name is unknown.
    """
    d = copy.deepcopy(d)
    base = d.pop("base", None)
    if base is not None:
        if base not in catalog.DESIGNS:
            raise UnknownNameError("base", base, list(catalog.DESIGNS))
        merged = design_to_dict(catalog.DESIGNS[base])
        merged.update(d)
        d = merged
    kind = d.pop("kind", "specta")
    if kind == "specta":
        _check_keys("", d, ["name", "ct_units", "continuous", "output_gearbox"])
        units = d.get("ct_units", [])
        if not isinstance(units, list | tuple):
            raise ConfigError("ct_units", units, "an array of tables")
        ct = tuple(_unit(CTUnitCfg, f"ct_units[{i}]", u) for i, u in enumerate(units))
        if "continuous" not in d:
            raise ConfigError("continuous", None, "a [continuous] table")
        cont = _unit(ContinuousUnitCfg, "continuous", d["continuous"])
        og = _part("output_gearbox", "output_gearbox", d.get("output_gearbox", "PLFE064"))
        return _build(
            SpectaDesign,
            source,
            dict(name=d.get("name", source), ct_units=ct, continuous=cont, output_gearbox=og),
        )
    if kind == "stiff":
        _check_keys("", d, ["name", "motor", "gearbox"])
        return _build(
            StiffDesign,
            source,
            dict(
                name=d.get("name", source),
                motor=_part("motor", "motor", d.get("motor")),
                gearbox=_part("gearbox", "gearbox", d.get("gearbox", "direct")),
            ),
        )
    raise ConfigError("kind", kind, '"specta" or "stiff"')


def load_design(path: str | Path) -> SpectaDesign | StiffDesign:
    """Read a design TOML file, or a catalog design name (e.g. ``specta-reference``).

    Raises:
        ConfigError: unreadable file, invalid TOML or an invalid value (names the field).
    """
    p = Path(path)
    if not p.exists() and str(path) in catalog.DESIGNS:
        return catalog.DESIGNS[str(path)]
    try:
        text = p.read_text()
    except OSError as e:
        names = ", ".join(sorted(catalog.DESIGNS))
        raise ConfigError(
            "design", str(path), f"a readable TOML file or a catalog design ({names}); {e.strerror}"
        ) from None
    try:
        d = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError("design", str(path), f"valid TOML ({e})") from None
    return design_from_dict(d, source=p.stem)


def _resolve(d: dict, parts: list[str], full: str) -> tuple[dict, str]:
    """Walk a dotted path through a design dict; unit names address units."""
    node: Any = d
    for i, key in enumerate(parts[:-1]):
        if isinstance(node, dict) and key in node and isinstance(node[key], dict):
            node = node[key]
            continue
        units = []
        if isinstance(node, dict):
            units = list(node.get("ct_units", ())) + (
                [node["continuous"]] if "continuous" in node else []
            )
        match = [u for u in units if u.get("name") == key]
        if not match:
            known = [k for k, val in node.items() if isinstance(val, dict)]
            known += [u["name"] for u in units]
            raise UnknownNameError(full, ".".join(parts[: i + 1]), known)
        node = match[0]
    leaf = parts[-1]
    if not isinstance(node, dict) or leaf not in node:
        raise UnknownNameError(full, full, list(node) if isinstance(node, dict) else [])
    return node, leaf


def get_value(design: SpectaDesign | StiffDesign, path: str) -> Any:
    """The value at dotted ``path`` in ``design`` (a part's name when the path ends at a
    part, e.g. ``unit1.motor``).

    Raises:
        UnknownNameError: the path does not exist.
    """
    node, leaf = _resolve(design_to_dict(design), path.split("."), path)
    value = node[leaf]
    return value.get("name") if isinstance(value, dict) else value


def with_override(design: SpectaDesign | StiffDesign, path: str, value: Any):
    """Return a copy of ``design`` with the field at dotted ``path`` set to ``value``.

    Paths address units by name: ``unit2.gearbox.eta``, ``unit1.motor`` (a catalog name),
    ``output_gearbox.eta``, ``continuous.gearbox.n``.

    Raises:
        UnknownNameError: the path does not exist; ConfigError: the value is invalid.
    """
    d = design_to_dict(design)
    node, leaf = _resolve(d, path.split("."), path)
    if leaf in ("motor", "gearbox", "spring") and isinstance(value, str):
        node[leaf] = value
    else:
        if isinstance(node[leaf], dict):
            raise ConfigError(path, value, "a leaf field (e.g. ...gearbox.eta) or a part name")
        node[leaf] = value
    try:
        return design_from_dict(d, source=design.name)
    except ConfigError as e:
        raise ConfigError(path, value, e.allowed) from None

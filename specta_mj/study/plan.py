"""A sweep's configuration and its expansion into self-contained, content-addressed points.

A point carries everything a worker needs (design, stiff design, task, solve options), so it
can run in another process or on another machine. Its ``key`` is a hash of exactly those
inputs: the same command always yields the same keys, which is what makes a sweep resumable
and duplicates impossible.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field

from specta_mj import validate as v
from specta_mj.design import SpectaDesign, StiffDesign
from specta_mj.design_io import load_design, with_override
from specta_mj.exceptions import ConfigError, UnknownNameError
from specta_mj.ocp.options import SolveOptions
from specta_mj.parts import LoadCfg
from specta_mj.solution import task_to_dict
from specta_mj.study.grid import Axis
from specta_mj.task import TaskCfg

TASK_AXES = ("theta_level_deg", "dtheta_deg")
"""The two axes of every map."""
FIXED_AXES = (*TASK_AXES, "MgL", "hysteresis", "design")
"""Coordinates every point has; ``--set`` paths come after them."""


@dataclass(frozen=True, kw_only=True)
class SweepCfg:
    """What to sweep: task grid, hysteresis, designs, design-parameter overrides, options."""

    theta_level_deg: tuple = (70,)
    """Mean angles of the oscillation [deg]."""
    dtheta_deg: tuple = (10,)
    """Oscillation amplitudes [deg]."""
    MgL: tuple = (15,)
    """Gravity torque amplitudes [N m]."""
    hysteresis: tuple = (0.0,)
    """Spring hysteresis fractions applied to every spring (0.1 = 10 %) [-]."""
    designs: tuple[str, ...] = ("specta-reference",)
    """SPECTA design files or catalog design names."""
    overrides: tuple[tuple[str, tuple], ...] = ()
    """``(dotted path, values)`` pairs, swept as a cartesian product; ``a+b`` as the path
    sets both fields to each value (e.g. the two GP22HP of the reference build)."""
    stiff: str = "stiff-reference"
    """The stiff equivalent (file or catalog name)."""
    options: dict = field(default_factory=dict)
    """Other :class:`~specta_mj.ocp.options.SolveOptions` fields (N1, N2, method, ...)."""
    rollout: bool = False
    """Also check each schedule in the MuJoCo co-simulation."""
    timeout_s: float | None = None
    """Give up a point's SPECTA solve after this long [s] (status ``timeout``); None: never."""

    def __post_init__(self) -> None:
        if self.timeout_s is not None:
            v.positive("--point-timeout", self.timeout_s)
        if "hysteresis" in self.options:
            raise ConfigError("options.hysteresis", self.options["hysteresis"], "a sweep axis")
        paths = [p for p, _ in self.overrides]
        if len(set(paths)) != len(paths):
            raise ConfigError("--set", paths, "each PATH at most once")

    def axes(self) -> list[Axis]:
        """The swept quantities in column order."""
        axes = [
            Axis(name="theta_level_deg", values=tuple(self.theta_level_deg)),
            Axis(name="dtheta_deg", values=tuple(self.dtheta_deg)),
            Axis(name="MgL", values=tuple(self.MgL)),
            Axis(name="hysteresis", values=tuple(self.hysteresis)),
            Axis(name="design", values=tuple(self.designs)),
        ]
        return axes + [Axis(name=p, values=tuple(v)) for p, v in self.overrides]

    def as_dict(self) -> dict:
        """JSON-ready form (stored in the study manifest)."""
        return {
            "theta_level_deg": list(self.theta_level_deg),
            "dtheta_deg": list(self.dtheta_deg),
            "MgL": list(self.MgL),
            "hysteresis": list(self.hysteresis),
            "designs": list(self.designs),
            "overrides": [[p, list(v)] for p, v in self.overrides],
            "stiff": self.stiff,
            "options": dict(self.options),
            "rollout": self.rollout,
            "timeout_s": self.timeout_s,
        }

    @classmethod
    def from_dict(cls, d: dict) -> SweepCfg:
        """Inverse of :meth:`as_dict` (raises ConfigError)."""
        d = dict(d)
        for k in ("theta_level_deg", "dtheta_deg", "MgL", "hysteresis", "designs"):
            if k in d:
                d[k] = tuple(d[k])
        d["overrides"] = tuple((p, tuple(v)) for p, v in d.get("overrides", ()))
        return cls(**d)


@dataclass(frozen=True, kw_only=True)
class PointSpec:
    """One point of a sweep, self-contained (picklable, no file access needed)."""

    key: str
    """Hash of the inputs below (16 hex digits); names the point's files."""
    coords: dict
    """Axis name -> value, in column order."""
    design: SpectaDesign
    stiff: StiffDesign
    task: TaskCfg
    options: dict
    """Keyword arguments of :class:`~specta_mj.ocp.options.SolveOptions`."""
    rollout: bool = False
    timeout_s: float | None = None
    """Time budget of the SPECTA solve [s] (a run setting, not part of the key)."""


def point_key(
    design: SpectaDesign, stiff: StiffDesign, task: TaskCfg, options: dict, rollout: bool
) -> str:
    """Content hash of a point's inputs (16 hex digits)."""
    blob = json.dumps(
        {
            "design": design.fingerprint(),
            "stiff": stiff.fingerprint(),
            "task": task_to_dict(task),
            "options": options,
            "rollout": rollout,
        },
        sort_keys=True,
        default=str,
    )
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def path_value(design: SpectaDesign, path: str):
    """The value at a ``--set`` path in ``design`` (a part's name for a part; the first
    field of an ``a+b`` path). Raises UnknownNameError for a path the design lacks."""
    from specta_mj.design_io import get_value

    return get_value(design, path.split("+")[0])


def _load_specta(source: str) -> SpectaDesign:
    d = load_design(source)
    if not isinstance(d, SpectaDesign):
        raise ConfigError("--design", source, 'a SPECTA design (kind = "specta")')
    return d


def _override(design: SpectaDesign, base: str, path: str, value) -> SpectaDesign:
    try:
        return with_override(design, path, value)
    except UnknownNameError as e:
        raise ConfigError(
            f"--set {path}", e.value, f"a path of design {base!r}: {e.allowed}"
        ) from None
    except ConfigError as e:
        raise ConfigError(f"--set {path}", value, e.allowed) from None


def _design_variants(cfg: SweepCfg) -> list[tuple[dict, SpectaDesign]]:
    """(coords, design) for every design x override combination; every value is checked."""
    bases = [(src, _load_specta(src)) for src in cfg.designs]
    names = [d.name for _, d in bases]
    out = []
    for src, base in bases:
        label = base.name if names.count(base.name) == 1 else src
        values = [v for _, v in cfg.overrides]
        for combo in itertools.product(*values):
            design = base
            coords = {"design": label}
            for (path, _), value in zip(cfg.overrides, combo, strict=True):
                for sub in path.split("+"):  # "a.eta+b.eta=..." sets both to each value
                    design = _override(design, base.name, sub, value)
                coords[path] = value
            out.append((coords, design))
    return out


def expand(cfg: SweepCfg) -> list[PointSpec]:
    """All points of a sweep, grouped so each worker can keep reusing one built solver.

    Raises:
        ConfigError: an unknown design path or file, or a value a design, task or the solve
            options refuse (the message names it); nothing has been computed then.
    """
    stiff = load_design(cfg.stiff)
    if not isinstance(stiff, StiffDesign):
        raise ConfigError("--stiff", cfg.stiff, 'a stiff design (kind = "stiff")')
    for h in cfg.hysteresis:
        SolveOptions(**cfg.options, hysteresis=h)
    tasks = {}
    for mgl, th, dth in itertools.product(cfg.MgL, cfg.theta_level_deg, cfg.dtheta_deg):
        try:
            load = LoadCfg(MgL=mgl)
        except ConfigError as e:
            raise ConfigError("--mgl", mgl, e.allowed) from None
        tasks[(mgl, th, dth)] = TaskCfg(theta_level_deg=th, dtheta_deg=dth, load=load)
    points = []
    for dcoords, design in _design_variants(cfg):
        for h in cfg.hysteresis:
            options = {**cfg.options, "hysteresis": h}
            for (mgl, th, dth), task in tasks.items():
                coords = {"theta_level_deg": th, "dtheta_deg": dth, "MgL": mgl, "hysteresis": h}
                coords.update(dcoords)
                key = point_key(design, stiff, task, options, cfg.rollout)
                points.append(
                    PointSpec(
                        key=key,
                        coords=coords,
                        design=design,
                        stiff=stiff,
                        task=task,
                        options=options,
                        rollout=cfg.rollout,
                        timeout_s=cfg.timeout_s,
                    )
                )
    seen: dict[str, dict] = {}
    for p in points:
        if p.key in seen:
            raise ConfigError("sweep", p.coords, f"distinct points (same inputs as {seen[p.key]})")
        seen[p.key] = p.coords
    return points

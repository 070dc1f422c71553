"""The solution file: what ``specta solve --out`` writes and ``specta rollout``/the viewer read.

Format (JSON, ``format = "specta-solution"``, ``format_version = 1``)::

    {
      "format": "specta-solution", "format_version": 1,
      "status": "optimal" | "infeasible" | "failed", "message": str,
      "design": {...design_to_dict...}, "design_fingerprint": str,
      "task": {theta_level_deg, dtheta_deg, freq_hz, t_rise, t_osc, t_return,
               load: {name, J_out, nu_out, MgL}},
      "options": {...SolveOptions...},
      "t": [N1 node times, s],
      "segment_edges_s": [N2 + 1 switch times, s],   # lock state constant in between
      "link": {"theta_rad", "omega_rad_s", "alpha_rad_s2", "torque_N_m"},   # task, at nodes
      "units": [ {                                   # CT units first, continuous last
          "name", "kind": "ct" | "continuous",
          "schedule": "CDDDDDDC"  (ct only; one letter per segment: L locked, C charging,
                                   D connected),
          "motor_speed_rad_s", "motor_angle_rad",                      # at the N1 nodes
          "spring_wind_rad" (ct only, at the N1 nodes),
          "current_A", "voltage_V": [N1 - 1]  # per interval: the current is held constant
                                    # over each interval (zero-order hold); the voltage is
                                    # R I + k_t w at the interval's mean speed
          "torque_N_m": [N1 - 1]   # per interval, at the unit's gearbox output (spring side
                                    # for a CT unit, output axis for the continuous unit)
          "energy": {...UnitEnergy...}
      } ],
      "output_gearbox": {"gearing_J", "axis_torque_N_m": [N1 - 1]},
      "totals": {"energy_J", "energy_no_regen_J", "joule_J", "friction_J", "gearing_J",
                 "output_gearbox_J", "hysteresis_J", "spring_stored_J", "kinetic_J",
                 "link_work_J", "balance_residual_J"},
      "stiff": {...UnitEnergy...},
      "solve_time_s": float, "nlp_count": int
    }

Lock states per CT unit follow from the schedule letter of the segment (``L`` = (0,0,0),
``C`` = (1,1,0), ``D`` = (0,1,1) for (psi, lambda, gamma)).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from specta_mj.design import SpectaDesign, design_to_dict
from specta_mj.design_io import design_from_dict
from specta_mj.exceptions import ConfigError, SolutionFormatError
from specta_mj.fileio import write_json_atomic
from specta_mj.parts import LoadCfg
from specta_mj.task import TaskCfg

FORMAT = "specta-solution"
FORMAT_VERSION = 1

MODE_LOCKS = {"L": (0, 0, 0), "C": (1, 1, 0), "D": (0, 1, 1)}
"""(psi, lambda, gamma) of each mode letter (spec section 1)."""


@dataclass
class UnitSolution:
    """One unit's optimal trajectory: speeds, angles and wind at the N1 nodes; current,
    voltage and torque per interval (N1 - 1, held constant over the interval)."""

    name: str
    kind: str
    current_A: np.ndarray
    voltage_V: np.ndarray
    motor_speed_rad_s: np.ndarray
    motor_angle_rad: np.ndarray
    torque_N_m: np.ndarray
    """Per interval, at the gearbox output [N m]."""
    energy: dict
    schedule: str = ""
    spring_wind_rad: np.ndarray | None = None


@dataclass
class Solution:
    """An energy-optimal SPECTA solution for one design and task (see module docstring)."""

    status: str
    message: str
    design: SpectaDesign
    task: TaskCfg
    options: dict
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    segment_edges_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    link: dict = field(default_factory=dict)
    units: list[UnitSolution] = field(default_factory=list)
    output_gearbox: dict = field(default_factory=dict)
    totals: dict = field(default_factory=dict)
    stiff: dict = field(default_factory=dict)
    solve_time_s: float = 0.0
    nlp_count: int = 0

    @property
    def ok(self) -> bool:
        """True when the status is ``optimal``."""
        return self.status == "optimal"

    def unit(self, name: str) -> UnitSolution:
        """The unit of that name (raises KeyError)."""
        for u in self.units:
            if u.name == name:
                return u
        raise KeyError(name)


def task_to_dict(task: TaskCfg) -> dict:
    """Plain-dict form of a task."""
    from dataclasses import asdict

    return asdict(task)


def task_from_dict(d: dict) -> TaskCfg:
    """Rebuild a task from :func:`task_to_dict` output (raises ConfigError)."""
    d = dict(d)
    load = LoadCfg(**d.pop("load", {}))
    return TaskCfg(load=load, **d)


def solution_to_dict(sol: Solution) -> dict:
    """JSON-ready dict of a solution."""
    units = []
    for u in sol.units:
        ud = {
            "name": u.name,
            "kind": u.kind,
            "schedule": u.schedule,
            "current_A": u.current_A,
            "voltage_V": u.voltage_V,
            "motor_speed_rad_s": u.motor_speed_rad_s,
            "motor_angle_rad": u.motor_angle_rad,
            "torque_N_m": u.torque_N_m,
            "energy": u.energy,
        }
        if u.spring_wind_rad is not None:
            ud["spring_wind_rad"] = u.spring_wind_rad
        units.append(ud)
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "status": sol.status,
        "message": sol.message,
        "design": design_to_dict(sol.design),
        "design_fingerprint": sol.design.fingerprint(),
        "task": task_to_dict(sol.task),
        "options": sol.options,
        "t": sol.t,
        "segment_edges_s": sol.segment_edges_s,
        "link": sol.link,
        "units": units,
        "output_gearbox": sol.output_gearbox,
        "totals": sol.totals,
        "stiff": sol.stiff,
        "solve_time_s": sol.solve_time_s,
        "nlp_count": sol.nlp_count,
    }


def save_solution(sol: Solution, path: str | Path) -> None:
    """Write a solution file atomically (the old file survives any failure)."""
    write_json_atomic(path, solution_to_dict(sol))


def _arr(x: Any) -> np.ndarray:
    return np.asarray(x, dtype=float)


def load_solution(path: str | Path) -> Solution:
    """Read a solution file.

    Raises:
        SolutionFormatError: missing, unreadable, corrupt, another format or version.
    """
    p = Path(path)
    try:
        d = json.loads(p.read_text())
    except FileNotFoundError:
        raise SolutionFormatError(f"solution file {str(p)!r} does not exist") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise SolutionFormatError(f"solution file {str(p)!r} is not valid JSON ({e})") from None
    if not isinstance(d, dict) or d.get("format") != FORMAT:
        got = d.get("format") if isinstance(d, dict) else type(d).__name__
        raise SolutionFormatError(f"{str(p)!r}: format = {got!r}, expected {FORMAT!r}")
    if d.get("format_version") != FORMAT_VERSION:
        raise SolutionFormatError(
            f"{str(p)!r}: format_version = {d.get('format_version')!r}, "
            f"this specta-mj reads version {FORMAT_VERSION}"
        )
    try:
        design = design_from_dict(d["design"])
        task = task_from_dict(d["task"])
        units = [
            UnitSolution(
                name=u["name"],
                kind=u["kind"],
                schedule=u.get("schedule", ""),
                current_A=_arr(u["current_A"]),
                voltage_V=_arr(u["voltage_V"]),
                motor_speed_rad_s=_arr(u["motor_speed_rad_s"]),
                motor_angle_rad=_arr(u["motor_angle_rad"]),
                torque_N_m=_arr(u["torque_N_m"]),
                energy=u["energy"],
                spring_wind_rad=_arr(u["spring_wind_rad"]) if "spring_wind_rad" in u else None,
            )
            for u in d["units"]
        ]
        sol = Solution(
            status=d["status"],
            message=d["message"],
            design=design,
            task=task,
            options=d["options"],
            t=_arr(d["t"]),
            segment_edges_s=_arr(d["segment_edges_s"]),
            link={k: _arr(val) for k, val in d["link"].items()},
            units=units,
            output_gearbox={
                k: (_arr(val) if isinstance(val, list) else val)
                for k, val in d["output_gearbox"].items()
            },
            totals=d["totals"],
            stiff=d["stiff"],
            solve_time_s=d.get("solve_time_s", 0.0),
            nlp_count=d.get("nlp_count", 0),
        )
    except (KeyError, TypeError, ValueError, ConfigError) as e:
        raise SolutionFormatError(f"{str(p)!r}: corrupt solution file ({e!r})") from None
    if d.get("design_fingerprint") != design.fingerprint():
        raise SolutionFormatError(f"{str(p)!r}: design data do not match design_fingerprint")
    return sol


def lock_states(schedule: str) -> np.ndarray:
    """(N2, 3) array of (psi, lambda, gamma) per segment for a schedule string."""
    try:
        return np.array([MODE_LOCKS[c] for c in schedule], dtype=int)
    except KeyError as e:
        raise SolutionFormatError(
            f"schedule {schedule!r}: unknown mode {e}; allowed L, C, D"
        ) from None

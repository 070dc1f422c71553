"""What ``specta view FILE`` opens: a rollout log (played as is) or a solution (rolled out).

The kind is decided by the file's content, not its name: an NPZ (zip) archive must be a
``specta-rollout`` log, a JSON document a ``specta-solution``; anything else is refused
with a one-line reason. The MuJoCo model is rebuilt from the design, load and model
settings recorded in the file, with the viewing scenery (floor, light) of
:func:`specta_mj.mjcf.add_scenery`.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import mujoco
import numpy as np

from specta_mj import mjcf
from specta_mj.design import SpectaDesign
from specta_mj.design_io import design_from_dict
from specta_mj.exceptions import ConfigError, SolutionFormatError, SpectaError
from specta_mj.rollout_log import FORMAT as LOG_FORMAT
from specta_mj.rollout_log import RolloutLog, load_rollout_log
from specta_mj.solution import FORMAT as SOLUTION_FORMAT
from specta_mj.solution import Solution, load_solution, task_from_dict
from specta_mj.viewer.recording import Recording

ZIP_MAGIC = b"PK\x03\x04"


def sniff(path: str | Path) -> str:
    """``"rollout"`` or ``"solution"`` from the file's first bytes (and JSON ``format``).

    Raises:
        SolutionFormatError: missing, a folder, empty, or neither kind (one line).
    """
    p = Path(path)
    if not p.exists():
        raise SolutionFormatError(f"{str(p)!r} does not exist")
    if p.is_dir():
        raise SolutionFormatError(f"{str(p)!r} is a folder, not a solution or rollout file")
    with p.open("rb") as f:
        head = f.read(64)
    if head.startswith(ZIP_MAGIC):
        return "rollout"
    if head.lstrip().startswith(b"{"):
        try:
            fmt = json.loads(p.read_text()).get("format")
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            raise SolutionFormatError(f"{str(p)!r} is not valid JSON ({e})") from None
        if fmt == SOLUTION_FORMAT:
            return "solution"
        raise SolutionFormatError(
            f"{str(p)!r}: format = {fmt!r}; specta view reads a {SOLUTION_FORMAT!r} JSON "
            f"or a {LOG_FORMAT!r} NPZ"
        )
    raise SolutionFormatError(
        f"{str(p)!r} is neither a {SOLUTION_FORMAT!r} JSON nor a {LOG_FORMAT!r} NPZ"
        + (" (the file is empty)" if not head else "")
    )


def model_for(design, load, model_cfg: dict | None = None) -> mujoco.MjModel:
    """The viewing model of a design: :func:`specta_mj.mjcf.build_spec` plus scenery."""
    cfg = mjcf.ModelCfg(**(model_cfg or {}))
    return mjcf.add_scenery(mjcf.build_spec(design, load, cfg)).compile()


def recording_from_log(log: RolloutLog, design, source: str = "rollout log") -> Recording:
    """Adapt a :class:`~specta_mj.rollout_log.RolloutLog` to what playback shows.

    Raises:
        SolutionFormatError: the arrays do not fit together (the message names the key).
    """
    a = log.arrays
    cts = design.ct_units if isinstance(design, SpectaDesign) else ()
    unit_names = tuple(log.meta.get("units") or design.unit_names)
    try:
        return Recording(
            time_s=np.asarray(a["time_s"], dtype=float),
            qpos=np.asarray(a["qpos"], dtype=float),
            lock_state=np.asarray(a["lock_state"], dtype=int),
            spring_wind_rad=np.asarray(a["spring_wind_rad"], dtype=float),
            spring_full_rad=np.array([u.spring.full_rad for u in cts], dtype=float),
            unit_names=unit_names,
            current_A=np.asarray(a["current_A"], dtype=float),
            motor_torque_N_m=np.asarray(a["motor_torque_N_m"], dtype=float),
            power_W=np.asarray(a["power_W"], dtype=float),
            energy_J=np.asarray(a["energy_J"], dtype=float),
            link_angle_rad=np.asarray(a["link_angle_rad"], dtype=float),
            link_ref_rad=np.asarray(a["link_ref_rad"], dtype=float),
            meta=log.meta,
        )
    except SolutionFormatError as e:
        raise SolutionFormatError(f"{source}: {e}") from None


def _design_and_load(meta: dict, source: str):
    try:
        design = design_from_dict(meta["design"])
        load = task_from_dict(meta["task"]).load
    except (KeyError, TypeError, ConfigError) as e:
        raise SolutionFormatError(f"{source}: meta_json has no usable design/task ({e})") from None
    if meta.get("design_fingerprint") not in (None, design.fingerprint()):
        raise SolutionFormatError(f"{source}: design data do not match design_fingerprint")
    return design, load


def open_log(path: str | Path) -> tuple[mujoco.MjModel, Recording]:
    """Model and recording of a rollout log file (raises SolutionFormatError)."""
    src = repr(str(path))
    log = load_rollout_log(path)
    design, load = _design_and_load(log.meta, src)
    try:
        model = model_for(design, load, log.meta.get("model_cfg"))
    except (TypeError, ConfigError) as e:
        raise SolutionFormatError(f"{src}: cannot rebuild its model ({e})") from None
    rec = recording_from_log(log, design, src)
    if log.meta.get("status") == "diverged":
        why = log.meta.get("message") or "the rollout diverged"
        sys.stderr.write(f"specta view: warning: {src}: {why}; showing it up to there\n")
    if rec.qpos.shape[1] != model.nq:
        raise SolutionFormatError(
            f"{src}: qpos has {rec.qpos.shape[1]} columns, the design's model has nq = {model.nq}"
        )
    return model, rec


def rollout_solution(sol: Solution) -> RolloutLog:
    """Roll a solution out with the co-simulation (:mod:`specta_mj.cosim`).

    Raises:
        SpectaError: the solution is not optimal, or the co-simulation is unavailable.
    """
    if not sol.ok:
        raise SolutionFormatError(
            f"solution status = {sol.status!r} ({sol.message}); only an optimal one can be played"
        )
    try:
        from specta_mj import cosim
    except ImportError:
        raise SpectaError(
            "rolling out a solution needs specta_mj.cosim, which this checkout lacks; "
            "open a rollout log (specta rollout --out) instead"
        ) from None
    result = cosim.rollout(sol)
    if not result.ok:
        sys.stderr.write(f"specta view: warning: {result.message}; showing it up to there\n")
    return result.log


def open_source(path: str | Path) -> tuple[mujoco.MjModel, Recording]:
    """Model and recording of a rollout log, or of a solution rolled out first.

    Raises:
        SolutionFormatError: see :func:`sniff`, :func:`open_log` and ``load_solution``.
    """
    if sniff(path) == "rollout":
        return open_log(path)
    sol = load_solution(path)
    log = rollout_solution(sol)
    model = model_for(sol.design, sol.task.load, log.meta.get("model_cfg"))
    return model, recording_from_log(log, sol.design, repr(str(path)))

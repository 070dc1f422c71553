"""The rollout log: what ``specta rollout --out`` writes and the viewer plays.

NPZ (``numpy.savez_compressed``), written atomically. ``T`` logged samples (every
``stride``-th simulation step, the first and the last always included), ``nq``/``nv`` the
model's sizes, ``neq`` its equalities, ``n_ct`` CT units, ``n_units`` all units (CT units
first, the continuous unit last, as in the solution file). Keys:

=====================  ==============  ======================================================
key                    shape / dtype   meaning
=====================  ==============  ======================================================
format                 str             ``"specta-rollout"``
format_version         int             ``1``
time_s                 (T,)            simulation time [s]
qpos                   (T, nq)         joint angles [rad] (model order, see meta joints)
qvel                   (T, nv)         joint speeds [rad/s]
eq_active              (T, neq) uint8  1 where the equality is engaged (meta equalities)
lock_state             (T, n_ct, 3) i1 (psi, lambda, gamma) per CT unit
spring_wind_rad        (T, n_ct)       spring wind angle (0 = fully unwound) [rad]
current_A              (T, n_units)    motor current of the step ending here [A]
voltage_V              (T, n_units)    terminal voltage ``R I + k_t w`` [V]
power_W                (T, n_units)    electrical power ``U I`` [W]
motor_torque_N_m       (T, n_units)    electromagnetic torque ``k_t I`` [N m]
motor_speed_rad_s      (T, n_units)    rotor speed [rad/s]
energy_J               (T, n_units)    cumulative electrical energy [J]
link_angle_rad         (T,)            link angle [rad]
link_ref_rad           (T,)            the task's reference angle [rad]
meta_json              str             JSON: see below
ledger_json            str             JSON: the loss ledger (``specta_mj.ledger``)
=====================  ==============  ======================================================

``meta_json`` holds ``design`` (design dict), ``design_fingerprint``, ``task`` (task dict),
``units``, ``ct_units``, ``joints``, ``equalities``, ``actuators`` (names in model order),
``dt_s``, ``stride``, ``status`` (``"completed"`` or ``"diverged"``), ``message``,
``model_cfg`` (the :class:`~specta_mj.mjcf.ModelCfg` used, to rebuild the model with
:func:`specta_mj.mjcf.build_spec`), ``controller`` and ``summary`` (the figures of
``specta rollout --json`` without the per-unit list). A diverged rollout keeps its log
up to the last finite step.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from specta_mj.exceptions import SolutionFormatError
from specta_mj.fileio import write_bytes_atomic

FORMAT = "specta-rollout"
FORMAT_VERSION = 1

ARRAY_KEYS = (
    "time_s", "qpos", "qvel", "eq_active", "lock_state", "spring_wind_rad", "current_A",
    "voltage_V", "power_W", "motor_torque_N_m", "motor_speed_rad_s", "energy_J",
    "link_angle_rad", "link_ref_rad",
)  # fmt: skip
"""Every array key of a version-1 log (all required)."""


@dataclass
class RolloutLog:
    """A rollout log in memory: ``arrays`` by key (see module docstring), ``meta``, ``ledger``."""

    arrays: dict[str, np.ndarray]
    meta: dict
    ledger: dict = field(default_factory=dict)

    def __getitem__(self, key: str) -> np.ndarray:
        return self.arrays[key]

    @property
    def n_samples(self) -> int:
        """Number of logged samples ``T``."""
        return int(self.arrays["time_s"].shape[0])


def save_rollout_log(log: RolloutLog, path: str | Path) -> None:
    """Write ``log`` as a compressed NPZ atomically (the old file survives any failure).

    Raises:
        SolutionFormatError: an array key is missing.
    """
    missing = [k for k in ARRAY_KEYS if k not in log.arrays]
    if missing:
        raise SolutionFormatError(f"rollout log: missing arrays {missing}")
    buf = io.BytesIO()
    np.savez_compressed(
        buf,
        format=np.array(FORMAT),
        format_version=np.array(FORMAT_VERSION),
        meta_json=np.array(json.dumps(log.meta, default=_json_default)),
        ledger_json=np.array(json.dumps(log.ledger, default=_json_default)),
        **{k: np.asarray(log.arrays[k]) for k in ARRAY_KEYS},
    )
    write_bytes_atomic(path, buf.getvalue())


def load_rollout_log(path: str | Path) -> RolloutLog:
    """Read a rollout log.

    Raises:
        SolutionFormatError: missing file, not an NPZ, another format or version, or a
            missing key (the message says which).
    """
    p = Path(path)
    if not p.exists():
        raise SolutionFormatError(f"rollout log {str(p)!r} does not exist")
    try:
        with np.load(p, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except (OSError, ValueError, zipfile.BadZipFile) as e:
        raise SolutionFormatError(f"rollout log {str(p)!r} is not a readable NPZ ({e})") from None
    fmt = str(data["format"]) if "format" in data else None
    if fmt != FORMAT:
        raise SolutionFormatError(f"{str(p)!r}: format = {fmt!r}, expected {FORMAT!r}")
    ver = int(data["format_version"]) if "format_version" in data else None
    if ver != FORMAT_VERSION:
        raise SolutionFormatError(
            f"{str(p)!r}: format_version = {ver!r}, this specta-mj reads version {FORMAT_VERSION}"
        )
    missing = [k for k in (*ARRAY_KEYS, "meta_json", "ledger_json") if k not in data]
    if missing:
        raise SolutionFormatError(f"{str(p)!r}: rollout log lacks keys {missing}")
    try:
        meta = json.loads(str(data["meta_json"]))
        ledger = json.loads(str(data["ledger_json"]))
    except json.JSONDecodeError as e:
        raise SolutionFormatError(f"{str(p)!r}: corrupt meta/ledger JSON ({e})") from None
    return RolloutLog(arrays={k: data[k] for k in ARRAY_KEYS}, meta=meta, ledger=ledger)


def _json_default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, tuple):
        return list(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")

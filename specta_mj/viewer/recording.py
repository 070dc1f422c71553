"""What playback shows: one rollout as time series, independent of the file it came from.

A :class:`Recording` is the viewer's view of a rollout log (``specta_mj/rollout_log.py`` is
the authority on the file); :mod:`specta_mj.viewer.source` builds it from a file, the tests
build it from arrays. Shapes: ``T`` frames, ``n_ct`` CT units, ``n_units = n_ct + 1``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from specta_mj.exceptions import SolutionFormatError
from specta_mj.solution import MODE_LOCKS

LOCK_NAMES = ("psi", "lambda", "gamma")
"""Order of the last axis of ``lock_state`` (spec section 1)."""

MODE_OF_LOCKS = {locks: mode for mode, locks in MODE_LOCKS.items()}
"""Mode letter of each allowed (psi, lambda, gamma); anything else is forbidden."""


@dataclass(frozen=True, kw_only=True)
class Recording:
    """A rollout, frame by frame, with the unit names needed to label it."""

    time_s: np.ndarray
    """(T,) frame times [s], strictly increasing."""
    qpos: np.ndarray
    """(T, nq) MuJoCo joint positions."""
    lock_state: np.ndarray
    """(T, n_ct, 3) int (psi, lambda, gamma) of each CT unit."""
    spring_wind_rad: np.ndarray
    """(T, n_ct) spring wind angle [rad] (0 = fully unwound)."""
    spring_full_rad: np.ndarray
    """(n_ct,) wind angle of a fully wound spring [rad] (scales the wind gauges)."""
    unit_names: tuple[str, ...]
    """Names of all units, CT units first, the continuous unit last."""
    current_A: np.ndarray
    """(T, n_units) motor currents [A]."""
    motor_torque_N_m: np.ndarray
    """(T, n_units) motor torques [N m]."""
    power_W: np.ndarray
    """(T, n_units) electrical power ``U I`` [W] (negative = recuperated)."""
    energy_J: np.ndarray
    """(T, n_units) cumulative electrical energy [J]."""
    link_angle_rad: np.ndarray
    """(T,) link angle [rad]."""
    link_ref_rad: np.ndarray | None = None
    """(T,) reference link angle [rad], when the rollout tracked one."""
    meta: dict = field(default_factory=dict)
    """Free-form metadata of the source (design, task, names)."""

    def __post_init__(self) -> None:
        T = len(self.time_s)
        if T < 1:
            raise SolutionFormatError("rollout has no frames: time_s is empty")
        if T > 1 and not np.all(np.diff(self.time_s) > 0):
            raise SolutionFormatError("rollout time_s is not strictly increasing")
        n_ct, n_units = len(self.spring_full_rad), len(self.unit_names)
        if n_units != n_ct + 1:
            raise SolutionFormatError(
                f"rollout has {n_units} unit names for {n_ct} CT units: expected {n_ct + 1}"
            )
        expect = {
            "qpos": (T, None),
            "lock_state": (T, n_ct, 3),
            "spring_wind_rad": (T, n_ct),
            "current_A": (T, n_units),
            "motor_torque_N_m": (T, n_units),
            "power_W": (T, n_units),
            "energy_J": (T, n_units),
            "link_angle_rad": (T,),
        }
        for key, shape in expect.items():
            got = np.shape(getattr(self, key))
            if len(got) != len(shape) or any(
                s is not None and g != s for g, s in zip(got, shape, strict=True)
            ):
                want = "(" + ", ".join("nq" if s is None else str(s) for s in shape) + ")"
                raise SolutionFormatError(f"rollout key {key!r} has shape {got}, expected {want}")

    @property
    def n_frames(self) -> int:
        """Number of frames ``T``."""
        return len(self.time_s)

    @property
    def ct_names(self) -> tuple[str, ...]:
        """Names of the CT units."""
        return self.unit_names[:-1]

    @property
    def duration_s(self) -> float:
        """Time of the last frame minus time of the first [s]."""
        return float(self.time_s[-1] - self.time_s[0])

    def frame_at(self, t_s: float) -> int:
        """Index of the last frame at or before ``t_s`` (clamped to the recording)."""
        i = int(np.searchsorted(self.time_s, t_s, side="right")) - 1
        return min(max(i, 0), self.n_frames - 1)

    def modes(self, frame: int) -> str:
        """Mode letters (``L``/``C``/``D``, ``?`` if forbidden) of every CT unit at a frame."""
        return "".join(
            MODE_OF_LOCKS.get(tuple(int(x) for x in s), "?") for s in self.lock_state[frame]
        )

"""Where the lock and spring overlays stand in a model.

Overlays stand where the model draws the parts: the midpoint of the named clutch discs and
the ratchet pawl of :mod:`specta_mj.mjcf` (``<unit>/psi_disc``, ``<unit>/psi_disc_in``,
``<unit>/gamma_disc_in``, ``<unit>/gamma_disc_out``, ``<unit>/ratchet_pawl``). A model
without them (any other MJCF) gets a row of overlay columns beside it (our choice, so any
model can be shown).
"""

from __future__ import annotations

import mujoco
import numpy as np

from specta_mj import names

UNIT_SPACING_M = 0.14
"""Column spacing for models without SPECTA part names [m]."""


def lock_engaged(lock_state: np.ndarray) -> np.ndarray:
    """Which locks are engaged, from (..., 3) (psi, lambda, gamma).

    A clutch is engaged at 1; the ratchet ``lambda`` holds the drum at 0 (spec section 1).
    """
    s = np.asarray(lock_state)
    return np.stack([s[..., 0] == 1, s[..., 1] == 0, s[..., 2] == 1], axis=-1)


def _geom_pos(model: mujoco.MjModel, data: mujoco.MjData, name: str) -> np.ndarray | None:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    return None if i < 0 else data.geom_xpos[i].copy()


def lock_sites(model: mujoco.MjModel, ct_names: tuple[str, ...]) -> np.ndarray:
    """(n_ct, 3 locks, 3) world positions [m] of psi, lambda, gamma of each CT unit.

    From the named clutch discs and pawl of :mod:`specta_mj.mjcf` at the model's reference
    pose (they only spin about their own axes); a row layout when they are missing.
    """
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    sites = []
    for i, u in enumerate(ct_names):
        parts = [
            [_geom_pos(model, data, f"{u}/psi_disc"), _geom_pos(model, data, f"{u}/psi_disc_in")],
            [_geom_pos(model, data, f"{u}/ratchet_pawl")],
            [
                _geom_pos(model, data, f"{u}/gamma_disc_in"),
                _geom_pos(model, data, f"{u}/gamma_disc_out"),
            ],
        ]
        if all(p is not None for lock in parts for p in lock):
            sites.append([np.mean(lock, axis=0) for lock in parts])
        else:
            base = np.array([-0.25, i * UNIT_SPACING_M, 0.0])
            sites.append([base + [0, -0.03, 0], base + [0, 0, -0.06], base + [0, 0.03, 0]])
    return np.array(sites, dtype=float).reshape(len(ct_names), 3, 3)


def drum_positions(model: mujoco.MjModel, ct_names: tuple[str, ...]) -> np.ndarray:
    """(n_ct, 3) drum body positions [m] (the lambda site lifted by 6 cm without a drum)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    sites = lock_sites(model, ct_names)
    out = []
    for i, u in enumerate(ct_names):
        b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, names.drum(u))
        out.append(data.xpos[b].copy() if b >= 0 else sites[i, 1] + [0, 0, 0.06])
    return np.array(out, dtype=float).reshape(len(ct_names), 3)

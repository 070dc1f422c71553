"""The 3D scene: MuJoCo geometry (via mjviser) plus SPECTA's lock and spring overlays.

Only rendering lives here; the loops that own time are :mod:`~specta_mj.viewer.playback`
and :mod:`~specta_mj.viewer.live`. Geometry conversion and batched body poses come from
``mjviser.ViserMujocoScene`` (one batched handle per distinct geometry); the overlays are
two more batched meshes, so one frame is a handful of messages whatever the unit count.

Lock drawing follows the source drawings: clutches (psi, gamma) red, the ratchet (lambda)
blue. An engaged lock (clutch closed, ratchet holding: psi = 1, lambda = 0, gamma = 1) is a
saturated disc pressed onto its shaft; an open one is a pale, translucent disc pushed away
by a visible gap. Each spring's wind level is a vertical amber bar inside a translucent
frame whose height is the spring's full length.
"""

from __future__ import annotations

import mujoco
import numpy as np
import trimesh
import viser
from mjviser import ViserMujocoScene

CLUTCH_RGB = (220, 30, 30)
"""Engaged clutch (psi, gamma): red, as in the source drawings."""
RATCHET_RGB = (30, 80, 230)
"""Engaged (holding) ratchet lambda: blue, as in the source drawings."""
CLUTCH_OPEN_RGB = (245, 190, 190)
RATCHET_OPEN_RGB = (190, 205, 250)
OPEN_OPACITY = 0.35
"""Opacity of an open lock's disc (engaged ones are opaque)."""
WIND_RGB = (240, 160, 20)
"""Spring wind bar: amber."""

LOCK_DISC_RADIUS_M = 0.018
LOCK_DISC_THICKNESS_M = 0.006
OPEN_GAP_M = 0.012
"""How far an open lock's disc moves off its shaft, so open and engaged differ in shape too."""
WIND_BAR_SIZE_M = (0.008, 0.008, 0.08)
"""Wind bar footprint and full height (x, y, z) [m] at 100 % wind."""
UNIT_SPACING_M = 0.09
"""Spacing of the overlay columns when the model has no per-unit body to anchor them to."""


def lock_engaged(lock_state: np.ndarray) -> np.ndarray:
    """Which locks are engaged, from (..., 3) (psi, lambda, gamma).

    A clutch is engaged at 1; the ratchet ``lambda`` holds the drum at 0 (spec section 1).
    """
    s = np.asarray(lock_state)
    return np.stack([s[..., 0] == 1, s[..., 1] == 0, s[..., 2] == 1], axis=-1)


def overlay_anchors(model: mujoco.MjModel, ct_names: tuple[str, ...]) -> np.ndarray:
    """Where each CT unit's overlays stand, (n_ct, 3) [m].

    Uses the unit's spring drum body when the model has one (named by
    ``specta_mj.names.drum_body`` if that module provides it); otherwise a row of columns
    beside the model's bounding box (our choice, so any model can be shown).
    """
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    try:
        from specta_mj import names  # issue 3's naming module; optional

        drum = getattr(names, "drum_body", None)
    except ImportError:
        drum = None
    anchors = []
    for i, unit in enumerate(ct_names):
        body_id = -1
        if drum is not None:
            body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, drum(unit))
        if body_id >= 0:
            anchors.append(data.xpos[body_id].copy())
        else:
            anchors.append(np.array([-0.25, (i - (len(ct_names) - 1) / 2) * UNIT_SPACING_M, 0.0]))
    return np.array(anchors, dtype=float).reshape(len(ct_names), 3)


class SpectaScene:
    """MuJoCo bodies plus lock discs, wind bars and unit labels in one viser scene.

    Args:
        server: The viser server to draw into.
        model: The MuJoCo model whose geometry is shown.
        ct_names: Names of the CT units (one overlay column each).
        spring_full_rad: (n_ct,) full wind of each spring [rad], the top of its gauge.
        anchors: (n_ct, 3) overlay positions [m]; default :func:`overlay_anchors`.
    """

    def __init__(
        self,
        server: viser.ViserServer,
        model: mujoco.MjModel,
        ct_names: tuple[str, ...],
        spring_full_rad: np.ndarray,
        anchors: np.ndarray | None = None,
    ) -> None:
        self.server = server
        self.model = model
        self.data = mujoco.MjData(model)
        self.ct_names = tuple(ct_names)
        self.spring_full_rad = np.asarray(spring_full_rad, dtype=float).reshape(-1)
        self.anchors = overlay_anchors(model, self.ct_names) if anchors is None else anchors
        self.bodies = ViserMujocoScene(server, model, num_envs=1)
        # Tracking would re-centre the scene on the moving link; the frame stays fixed.
        self.bodies.camera_tracking_enabled = False
        n = len(self.ct_names)
        self._lock_base = self._lock_positions()
        disc = trimesh.creation.cylinder(
            radius=LOCK_DISC_RADIUS_M, height=LOCK_DISC_THICKNESS_M, sections=24
        )
        # Discs face the viewer's y axis: the cylinder axis (z) is turned onto y.
        wxyz = np.tile([np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0], (3 * n, 1))
        self.lock_discs = server.scene.add_batched_meshes_simple(
            "/specta/locks",
            disc.vertices,
            disc.faces,
            batched_wxyzs=wxyz,
            batched_positions=self._lock_base.reshape(-1, 3),
            batched_colors=np.zeros((3 * n, 3), dtype=np.uint8),
            batched_opacities=np.ones(3 * n),
            lod="off",
            cast_shadow=False,
        )
        bar = trimesh.creation.box(extents=WIND_BAR_SIZE_M)
        bar.apply_translation([0.0, 0.0, WIND_BAR_SIZE_M[2] / 2])  # grows upwards
        bar_base = self.anchors + np.array([0.0, 0.0, 2.5 * LOCK_DISC_RADIUS_M])
        self._bar_base = bar_base
        ident = np.tile([1.0, 0.0, 0.0, 0.0], (max(n, 1), 1))[:n]
        self.wind_bars = server.scene.add_batched_meshes_simple(
            "/specta/wind",
            bar.vertices,
            bar.faces,
            batched_wxyzs=ident,
            batched_positions=bar_base,
            batched_scales=np.ones((n, 3)),
            batched_colors=WIND_RGB,
            lod="off",
            cast_shadow=False,
        )
        frame = trimesh.creation.box(extents=np.array(WIND_BAR_SIZE_M) * [1.6, 1.6, 1.0])
        frame.apply_translation([0.0, 0.0, WIND_BAR_SIZE_M[2] / 2])
        self.wind_frames = server.scene.add_batched_meshes_simple(
            "/specta/wind_full",
            frame.vertices,
            frame.faces,
            batched_wxyzs=ident,
            batched_positions=bar_base,
            batched_colors=(120, 120, 120),
            opacity=0.25,
            lod="off",
            cast_shadow=False,
        )
        self.labels = [
            server.scene.add_label(
                f"/specta/label/{name}",
                name,
                position=bar_base[i] + [0.0, 0.0, WIND_BAR_SIZE_M[2] + 0.02],
                anchor="bottom-center",
            )
            for i, name in enumerate(self.ct_names)
        ]
        self.lock_state = np.zeros((n, 3), dtype=int)
        self.wind_fraction = np.zeros(n)
        self._aim_initial_camera()

    def _aim_initial_camera(self) -> None:
        """Look at the model and the overlays from the front (-y), slightly above.

        The link swings in the x-z plane (hinge about y), so this is the view of the
        source drawings; distance from the model's extent (our choice).
        """
        points = np.vstack([self.model.stat.center[None, :], self.anchors])
        center = 0.5 * (points.min(axis=0) + points.max(axis=0))
        radius = max(float(self.model.stat.extent), float(np.ptp(points, axis=0).max()), 0.1)
        direction = np.array([0.35, -1.0, 0.45])
        cam = self.server.initial_camera
        cam.look_at = center
        cam.position = center + 1.6 * radius * direction / np.linalg.norm(direction)
        cam.up = (0.0, 0.0, 1.0)

    def _lock_positions(self) -> np.ndarray:
        """(n_ct, 3 locks, 3) disc positions when engaged: psi, lambda, gamma side by side."""
        offsets = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]) * (
            2.4 * LOCK_DISC_RADIUS_M
        )
        return self.anchors[:, None, :] + offsets[None, :, :]

    def update(self, qpos: np.ndarray, lock_state: np.ndarray, spring_wind_rad: np.ndarray) -> None:
        """Show one instant: body poses from ``qpos``, locks (n_ct, 3), wind (n_ct,) [rad]."""
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        self.lock_state = np.asarray(lock_state, dtype=int).reshape(len(self.ct_names), 3)
        self.wind_fraction = np.clip(
            np.asarray(spring_wind_rad, dtype=float) / self.spring_full_rad, 0.0, 1.0
        )
        engaged = lock_engaged(self.lock_state)
        is_clutch = np.array([True, False, True])
        on_rgb = np.where(is_clutch[:, None], CLUTCH_RGB, RATCHET_RGB)
        off_rgb = np.where(is_clutch[:, None], CLUTCH_OPEN_RGB, RATCHET_OPEN_RGB)
        colors = np.where(engaged[..., None], on_rgb[None], off_rgb[None]).astype(np.uint8)
        gap = np.where(engaged, 0.0, OPEN_GAP_M)[..., None] * np.array([1.0, 0.0, 0.0])
        with self.server.atomic():
            self.bodies.update_from_mjdata(self.data)
            self.lock_discs.batched_positions = (self._lock_base + gap).reshape(-1, 3)
            self.lock_discs.batched_colors = colors.reshape(-1, 3)
            self.lock_discs.batched_opacities = np.where(engaged, 1.0, OPEN_OPACITY).reshape(-1)
            scales = np.ones((len(self.ct_names), 3))
            scales[:, 2] = np.maximum(self.wind_fraction, 1e-3)  # zero scale breaks shading
            self.wind_bars.batched_scales = scales

"""The 3D scene: MuJoCo geometry (via mjviser) plus SPECTA's lock and spring overlays.

Only rendering lives here; the loops that own time are :mod:`~specta_mj.viewer.playback`
and :mod:`~specta_mj.viewer.live`. Geometry conversion and batched body poses come from
``mjviser.ViserMujocoScene`` (one batched handle per distinct geometry); the overlays are
four more batched meshes, so one frame is a handful of messages whatever the unit count.

Lock drawing follows the source drawings: clutches (psi, gamma) red, the ratchet pawl
(lambda) blue. An engaged lock (clutch closed, ratchet holding: psi = 1, lambda = 0,
gamma = 1) is drawn saturated and opaque around the clutch discs / on the drum; an open one
is pale, translucent and thinner (clutch) or pulled away from the drum (pawl). Each
spring's wind level is a vertical amber bar beside its drum inside a translucent frame
whose height is the spring's full length.

Where the overlays stand is :mod:`specta_mj.viewer.layout`'s business.
"""

from __future__ import annotations

import mujoco
import numpy as np
import trimesh
import viser
from mjviser import ViserMujocoScene
from mjviser.conversions import get_body_name

from specta_mj.viewer.layout import drum_positions, lock_engaged, lock_sites

CLUTCH_RGB = (220, 30, 30)
"""Engaged clutch (psi, gamma): red, as in the source drawings."""
RATCHET_RGB = (30, 80, 230)
"""Engaged (holding) ratchet lambda: blue, as in the source drawings."""
CLUTCH_OPEN_RGB = (245, 190, 190)
RATCHET_OPEN_RGB = (190, 205, 250)
OPEN_OPACITY = 0.35
"""Opacity of an open lock (engaged ones are opaque)."""
WIND_RGB = (240, 160, 20)
"""Spring wind bar: amber."""

CLUTCH_RADIUS_M = 0.040
CLUTCH_WIDTH_M = 0.014
"""Engaged clutch ring around the two discs [m]; an open one is drawn half as wide."""
PAWL_HALF_M = (0.010, 0.012, 0.016)
PAWL_LIFT_M = 0.015
"""How far an open pawl is drawn away from the drum [m] (the solenoid pulled it)."""
WIND_BAR_SIZE_M = (0.012, 0.012, 0.12)
"""Wind bar footprint and full height (x, y, z) [m] at 100 % wind."""
WIND_BAR_OFFSET_M = (-0.07, 0.0, -0.06)
"""Wind bar foot relative to the unit's drum [m]."""
ENVIRONMENT_INTENSITY = 0.8
"""Image-based light of the full-quality rendering (mjviser's default)."""


class SpectaScene:
    """MuJoCo bodies plus lock overlays, wind bars and unit labels in one viser scene.

    Args:
        server: The viser server to draw into.
        model: The MuJoCo model whose geometry is shown.
        ct_names: Names of the CT units (one overlay set each).
        spring_full_rad: (n_ct,) full wind of each spring [rad], the top of its gauge.
    """

    def __init__(
        self,
        server: viser.ViserServer,
        model: mujoco.MjModel,
        ct_names: tuple[str, ...],
        spring_full_rad: np.ndarray,
    ) -> None:
        self.server = server
        self.model = model
        self.data = mujoco.MjData(model)
        self.ct_names = tuple(ct_names)
        n = len(self.ct_names)
        self.spring_full_rad = np.asarray(spring_full_rad, dtype=float).reshape(n)
        self.lock_sites = lock_sites(model, self.ct_names)
        self.drums = drum_positions(model, self.ct_names)
        self.bodies = ViserMujocoScene(server, model, num_envs=1)
        # Tracking would re-centre the scene on the moving link; the frame stays fixed.
        self.bodies.camera_tracking_enabled = False
        self.lock_state = np.zeros((n, 3), dtype=int)
        self.wind_fraction = np.zeros(n)
        opts = dict(lod="off", cast_shadow=False, receive_shadow=False)
        ring = trimesh.creation.cylinder(radius=CLUTCH_RADIUS_M, height=1.0, sections=32)
        # Clutch axes are the model's hinge axis y: turn the cylinder's z onto y.
        y_axis = np.tile([np.sqrt(0.5), -np.sqrt(0.5), 0.0, 0.0], (2 * n, 1))
        self.clutches = server.scene.add_batched_meshes_simple(
            "/specta/clutches",
            ring.vertices,
            ring.faces,
            batched_wxyzs=y_axis,
            batched_positions=self.lock_sites[:, [0, 2]].reshape(-1, 3),
            batched_scales=np.ones((2 * n, 3)),
            batched_colors=np.full((2 * n, 3), CLUTCH_OPEN_RGB, dtype=np.uint8),
            batched_opacities=np.ones(2 * n),
            **opts,
        )
        pawl = trimesh.creation.box(extents=2 * np.array(PAWL_HALF_M))
        ident = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
        self.pawls = server.scene.add_batched_meshes_simple(
            "/specta/pawls",
            pawl.vertices,
            pawl.faces,
            batched_wxyzs=ident,
            batched_positions=self.lock_sites[:, 1],
            batched_colors=np.full((n, 3), RATCHET_OPEN_RGB, dtype=np.uint8),
            batched_opacities=np.ones(n),
            **opts,
        )
        bar = trimesh.creation.box(extents=WIND_BAR_SIZE_M)
        bar.apply_translation([0.0, 0.0, WIND_BAR_SIZE_M[2] / 2])  # grows upwards
        self.bar_base = self.drums + np.array(WIND_BAR_OFFSET_M)
        self.wind_bars = server.scene.add_batched_meshes_simple(
            "/specta/wind",
            bar.vertices,
            bar.faces,
            batched_wxyzs=ident,
            batched_positions=self.bar_base,
            batched_scales=np.ones((n, 3)),
            batched_colors=WIND_RGB,
            **opts,
        )
        frame = trimesh.creation.box(extents=np.array(WIND_BAR_SIZE_M) * [1.8, 1.8, 1.0])
        frame.apply_translation([0.0, 0.0, WIND_BAR_SIZE_M[2] / 2])
        self.wind_frames = server.scene.add_batched_meshes_simple(
            "/specta/wind_full",
            frame.vertices,
            frame.faces,
            batched_wxyzs=ident,
            batched_positions=self.bar_base,
            batched_colors=(120, 120, 120),
            opacity=0.25,
            **opts,
        )
        self.labels = [
            server.scene.add_label(
                f"/specta/label/{name}",
                name,
                position=self.bar_base[i] + [0.0, 0.0, WIND_BAR_SIZE_M[2] + 0.015],
                anchor="bottom-center",
            )
            for i, name in enumerate(self.ct_names)
        ]
        self.floors = self._own_floors()
        self.full_quality = True
        self._aim_initial_camera()

    def _own_floors(self) -> list[viser.GridHandle]:
        """mjviser's grid of each plane geom, re-added so that it can be hidden.

        A scene node added under an existing name replaces it, so the grid keeps the path
        mjviser gives it (``/fixed_bodies/<body>/<geom>``) and its look.
        """
        m = self.model
        floors = []
        for g in np.flatnonzero(m.geom_type == mujoco.mjtGeom.mjGEOM_PLANE):
            body = get_body_name(m, int(m.geom_bodyid[g]))
            geom = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, int(g))
            floors.append(
                self.server.scene.add_grid(
                    f"/fixed_bodies/{body}/{geom}",
                    infinite_grid=True,
                    fade_distance=50.0,
                    shadow_opacity=0.2,
                    plane_opacity=0.4,
                    position=m.geom_pos[g],
                    wxyz=m.geom_quat[g],
                )
            )
        return floors

    def set_full_quality(self, on: bool) -> None:
        """Shadows, image-based light and the grid floor (on), or plain lighting and no
        floor, which software WebGL draws about three times faster (off): filling the
        screen with a lit floor is what costs most without a GPU."""
        self.full_quality = bool(on)
        handles = [g.handle for g in self.bodies._mesh_groups]
        handles += list(self.bodies._fixed_geom_handles.values())
        with self.server.atomic():
            for h in handles:
                h.cast_shadow = self.full_quality
                h.receive_shadow = self.full_quality
            for grid in self.floors:
                grid.visible = self.full_quality
            if self.full_quality:
                self.server.scene.configure_environment_map(
                    environment_intensity=ENVIRONMENT_INTENSITY
                )
            else:
                self.server.scene.configure_environment_map(None)

    def add_quality_gui(self) -> viser.GuiCheckboxHandle:
        """A checkbox for :meth:`set_full_quality` in the current GUI container."""
        box = self.server.gui.add_checkbox(
            "Shadows + ambient light",
            initial_value=self.full_quality,
            hint="Off: no shadows, ambient light or floor; several times faster without a GPU.",
        )

        @box.on_update
        def _(_event) -> None:
            self.set_full_quality(box.value)

        return box

    def _aim_initial_camera(self) -> None:
        """Look at every drawn geom and overlay obliquely from the front (-x, -y), above.

        Every hinge of the model turns about y, so an oblique view shows the drums' faces
        and the units side by side; the distance fits the bounding box of the geoms
        (planes excluded) at the reference pose.
        """
        data = mujoco.MjData(self.model)
        mujoco.mj_kinematics(self.model, data)
        solid = self.model.geom_type != mujoco.mjtGeom.mjGEOM_PLANE
        points = np.vstack([data.geom_xpos[solid], self.drums, self.bar_base])
        lo, hi = points.min(axis=0), points.max(axis=0)
        center = 0.5 * (lo + hi)
        radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.1)
        direction = np.array([-0.9, -1.0, 0.55])
        cam = self.server.initial_camera
        cam.look_at = center
        cam.position = center + 2.0 * radius * direction / np.linalg.norm(direction)
        cam.up = (0.0, 0.0, 1.0)

    def update(self, qpos: np.ndarray, lock_state: np.ndarray, spring_wind_rad: np.ndarray) -> None:
        """Show one instant: body poses from ``qpos``, locks (n_ct, 3), wind (n_ct,) [rad]."""
        n = len(self.ct_names)
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        self.lock_state = np.asarray(lock_state, dtype=int).reshape(n, 3)
        self.wind_fraction = np.clip(
            np.asarray(spring_wind_rad, dtype=float).reshape(n) / self.spring_full_rad, 0.0, 1.0
        )
        on = lock_engaged(self.lock_state)
        clutch_on = on[:, [0, 2]].reshape(-1)
        scales = np.ones((2 * n, 3))
        scales[:, 2] = np.where(clutch_on, CLUTCH_WIDTH_M, 0.5 * CLUTCH_WIDTH_M)
        pawl_lift = np.where(on[:, 1], 0.0, PAWL_LIFT_M)[:, None] * np.array([0.0, 0.0, -1.0])
        wind_scales = np.ones((n, 3))
        wind_scales[:, 2] = np.maximum(self.wind_fraction, 1e-3)  # zero scale breaks shading
        with self.server.atomic():
            self.bodies.update_from_mjdata(self.data)
            self.clutches.batched_colors = np.where(
                clutch_on[:, None], CLUTCH_RGB, CLUTCH_OPEN_RGB
            ).astype(np.uint8)
            self.clutches.batched_opacities = np.where(clutch_on, 1.0, OPEN_OPACITY)
            self.clutches.batched_scales = scales
            self.pawls.batched_colors = np.where(
                on[:, 1, None], RATCHET_RGB, RATCHET_OPEN_RGB
            ).astype(np.uint8)
            self.pawls.batched_opacities = np.where(on[:, 1], 1.0, OPEN_OPACITY)
            self.pawls.batched_positions = self.lock_sites[:, 1] + pawl_lift
            self.wind_bars.batched_scales = wind_scales

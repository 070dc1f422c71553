"""Playback of a recorded rollout: the loop that owns time (play, pause, speed, scrub).

The scene (:mod:`~specta_mj.viewer.scene`) only draws; this module decides which frame is
shown. Time advances by ``speed * wall-clock dt`` while playing and wraps at the end; the
time slider seeks. The frame shown is the last one at or before the playback time (no
interpolation between logged frames: what is shown was simulated).
"""

from __future__ import annotations

import threading
import time

import viser

from specta_mj.viewer.charts import TimeCharts, rollout_chart_specs
from specta_mj.viewer.gui import status_html
from specta_mj.viewer.recording import Recording
from specta_mj.viewer.scene import SpectaScene

SPEEDS = ("0.1x", "0.25x", "0.5x", "1x", "2x", "5x", "10x")
"""Playback speeds offered (simulated seconds per wall-clock second)."""
RENDER_HZ = 60.0
"""Target frame rate of the playback loop."""
GUI_HZ = 15.0
"""How often the time display, status panel and slider follow playback (and every seek):
text changing 60 times a second is unreadable, and re-laying out the panel is what costs
a browser most after the 3D view."""
CHART_HZ = 10.0
"""How often the chart cursors follow playback (they also follow every seek)."""


class Playback:
    """Plays a :class:`Recording` in a :class:`SpectaScene` with its GUI.

    Args:
        server: The viser server (GUI is added to it).
        scene: The scene to draw into, built for the recording's model.
        recording: The rollout to play.
        charts: Add the uPlot charts (off in benchmarks that time the scene alone).
    """

    def __init__(
        self,
        server: viser.ViserServer,
        scene: SpectaScene,
        recording: Recording,
        charts: bool = True,
    ) -> None:
        self.server, self.scene, self.rec = server, scene, recording
        self.t_s = float(recording.time_s[0])
        self.speed = 1.0
        self.playing = False
        self.frame = -1
        self._syncing = False
        self._last_chart_wall = 0.0
        self._last_gui_wall = 0.0
        self._stop = threading.Event()
        # GUI callbacks run on viser's threads, the loop on its own: one frame at a time.
        self._lock = threading.RLock()
        dt = recording.duration_s / max(recording.n_frames - 1, 1)
        with server.gui.add_folder("Playback"):
            self.play_button = server.gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
            self.speed_dropdown = server.gui.add_dropdown("Speed", SPEEDS, initial_value="1x")
            self.time_slider = server.gui.add_slider(
                "Time [s]",
                min=float(recording.time_s[0]),
                max=float(recording.time_s[-1]) if recording.n_frames > 1 else 1.0,
                step=max(dt, 1e-4),
                initial_value=self.t_s,
            )
            self.status = server.gui.add_html(self._status())
        with server.gui.add_folder("View", expand_by_default=False):
            self.quality_checkbox = scene.add_quality_gui()
        self.charts = None
        if charts:
            with server.gui.add_folder("Charts"):
                self.charts = TimeCharts(
                    server, recording.time_s, recording.unit_names, rollout_chart_specs(recording)
                )

        @self.play_button.on_click
        def _(_event) -> None:
            self.set_playing(not self.playing)

        @self.speed_dropdown.on_update
        def _(_event) -> None:
            self.speed = float(self.speed_dropdown.value.rstrip("x"))

        @self.time_slider.on_update
        def _(_event) -> None:
            if not self._syncing:
                self.seek(float(self.time_slider.value))

        self.show(self.rec.frame_at(self.t_s), force=True)

    def _status(self) -> str:
        f = max(self.frame, 0)
        return status_html(
            float(self.rec.time_s[f]),
            self.rec.ct_names,
            self.rec.lock_state[f],
            self.scene.wind_fraction,
            self.rec.unit_names,
            self.rec.energy_J[f],
        )

    def set_playing(self, playing: bool) -> None:
        """Start or pause playback (the button label follows)."""
        self.playing = playing
        self.play_button.label = "Pause" if playing else "Play"
        self.play_button.icon = viser.Icon.PLAYER_PAUSE if playing else viser.Icon.PLAYER_PLAY
        if not playing and self.frame >= 0:
            self.show(self.frame, force=True)  # the panel states exactly where it stopped

    def seek(self, t_s: float) -> None:
        """Show the frame at time ``t_s`` [s] (clamped), charts included."""
        with self._lock:
            self.t_s = min(max(t_s, float(self.rec.time_s[0])), float(self.rec.time_s[-1]))
            self.show(self.rec.frame_at(self.t_s), force=True)

    def show(self, frame: int, force: bool = False) -> None:
        """Draw frame ``frame`` (poses every frame; panel, slider and chart cursors at most
        :data:`GUI_HZ` / :data:`CHART_HZ` unless ``force``)."""
        with self._lock:
            self._show(frame, force)

    def _show(self, frame: int, force: bool) -> None:
        r = self.rec
        if frame != self.frame:
            self.frame = frame
            self.scene.update(r.qpos[frame], r.lock_state[frame], r.spring_wind_rad[frame])
        now = time.perf_counter()
        shown_s = float(r.time_s[max(self.frame, 0)])
        if force or now - self._last_gui_wall >= 1 / GUI_HZ:
            self._last_gui_wall = now
            self.status.content = self._status()
            self._syncing = True
            try:
                self.time_slider.value = shown_s
            finally:
                self._syncing = False
        if self.charts is not None and (force or now - self._last_chart_wall >= 1 / CHART_HZ):
            self._last_chart_wall = now
            self.charts.set_cursor(shown_s)

    def tick(self, wall_dt_s: float) -> None:
        """Advance playback by ``wall_dt_s`` of wall-clock time and draw."""
        if not self.playing:
            return
        with self._lock:
            t0, t1 = float(self.rec.time_s[0]), float(self.rec.time_s[-1])
            self.t_s += self.speed * wall_dt_s
            if self.t_s > t1:
                self.t_s = t0 + (self.t_s - t1) % max(t1 - t0, 1e-9)
            self.show(self.rec.frame_at(self.t_s))

    def run(self) -> None:
        """Loop at :data:`RENDER_HZ` until :meth:`stop` (or Ctrl+C in the caller)."""
        last = time.perf_counter()
        while not self._stop.is_set():
            now = time.perf_counter()
            self.tick(now - last)
            last = now
            self._stop.wait(max(0.0, 1 / RENDER_HZ - (time.perf_counter() - now)))

    def stop(self) -> None:
        """Make :meth:`run` return."""
        self._stop.set()


def prepare_playback(path: str):
    """Load ``path`` (log or solution) now; return ``start(server) -> Playback``.

    Loading before the server starts means a bad file fails with its one-line error
    without ever opening a port.

    Raises:
        SolutionFormatError: see :func:`specta_mj.viewer.source.open_source`.
    """
    from specta_mj.viewer.source import open_source

    model, recording = open_source(path)

    def start(server: viser.ViserServer) -> Playback:
        scene = SpectaScene(server, model, recording.ct_names, recording.spring_full_rad)
        return Playback(server, scene, recording)

    return start

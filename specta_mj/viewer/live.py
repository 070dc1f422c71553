"""Live mode: the co-simulation runs inside the viewer and the user drives it from the GUI.

Per CT unit the GUI offers only the three allowed lock states (locked, charging, connected;
spec section 1) and a motor current; the continuous unit takes a current or holds a link
angle. Reset returns to rest with every spring unwound and every unit locked. So a user
can charge a spring by hand, lock it, connect it and watch it lift the link while the
ledger and the charts run. The simulation itself is :mod:`specta_mj.viewer.livesim`.
"""

from __future__ import annotations

import threading
import time

import numpy as np
import viser

from specta_mj import catalog
from specta_mj.design_io import load_design
from specta_mj.exceptions import SimulationDivergedError
from specta_mj.solution import MODE_LOCKS
from specta_mj.viewer.charts import RollingCharts
from specta_mj.viewer.gui import MODE_TEXT, status_html
from specta_mj.viewer.livesim import LiveSim
from specta_mj.viewer.scene import SpectaScene

MODE_LABELS = {
    mode: f"{mode} {MODE_TEXT[mode].lower()} ({','.join(map(str, locks))})"
    for mode, locks in MODE_LOCKS.items()
}
"""GUI labels of the allowed lock states, e.g. ``C charging (1,1,0)`` (psi, lambda, gamma)."""
SPEEDS = ("0.1x", "0.25x", "0.5x", "1x", "2x")
RENDER_HZ = 30.0
"""Rate of the real-time loop: simulate, then draw the scene."""
GUI_HZ = 10.0
"""Rate of the status and ledger panels (numbers changing faster are unreadable)."""
CHART_PERIOD_S = 0.1
"""Simulated time between two samples of the live charts (30 s shown) [s]."""


def ledger_html(sim: LiveSim) -> str:
    """The live ledger: electrical energy and Joule loss per unit, stored energies."""
    rows = ['<table style="width:100%;font-size:0.85em"><tr><th>unit</th><th>I [A]</th>'
            "<th>U [V]</th><th>E [J]</th><th>Joule [J]</th></tr>"]  # fmt: skip
    for i, u in enumerate(sim.units):
        rows.append(
            f"<tr><td>{u.name}</td><td>{sim.current_A[i]:+.2f}</td><td>{sim.voltage_V[i]:+.2f}"
            f"</td><td>{sim.energy_J[i]:.2f}</td><td>{sim.joule_J[i]:.2f}</td></tr>"
        )
    rows.append("</table>")
    pot, kin = sim.link_energy_J()
    springs = ", ".join(
        f"{u.name} {e:.2f} J"
        for u, e in zip(sim.design.ct_units, sim.spring_energy_J(), strict=True)
    )
    th = np.degrees(sim.data.qpos[sim.link_qpos])
    rows.append(
        f'<div style="font-size:0.85em">link {th:+.1f} deg; potential {pot:.2f} J, '
        f"kinetic {kin:.3f} J; springs: {springs or 'none'}</div>"
    )
    return "".join(rows)


class LiveViewer:
    """GUI and real-time loop around a :class:`LiveSim`.

    Args:
        server: The viser server.
        sim: The simulation to drive.
    """

    def __init__(self, server: viser.ViserServer, sim: LiveSim) -> None:
        self.server, self.sim = server, sim
        design = sim.design
        self.scene = SpectaScene(
            server,
            sim.model,
            tuple(u.name for u in design.ct_units),
            np.array([u.spring.full_rad for u in design.ct_units]),
        )
        self.running = True
        self.speed = 1.0
        self._stop = threading.Event()
        gui = server.gui
        with gui.add_folder("Live simulation"):
            self.run_button = gui.add_button("Pause", icon=viser.Icon.PLAYER_PAUSE)
            self.reset_button = gui.add_button("Reset", icon=viser.Icon.REFRESH)
            self.speed_dropdown = gui.add_dropdown("Speed", SPEEDS, initial_value="1x")
            self.status = gui.add_html("")
            self.ledger = gui.add_html("")
        with gui.add_folder("View", expand_by_default=False):
            self.quality_checkbox = self.scene.add_quality_gui()
        self.mode_inputs: dict[str, viser.GuiDropdownHandle] = {}
        self.current_inputs: dict[str, viser.GuiSliderHandle] = {}
        for u in design.ct_units:
            with gui.add_folder(f"{u.name} (CT)"):
                dd = gui.add_dropdown("Lock state", tuple(MODE_LABELS.values()))
                dd.value = MODE_LABELS["L"]
                self.mode_inputs[u.name] = dd
                self.current_inputs[u.name] = self._current_slider(u)
            dd.on_update(self._mode_callback(u.name))
        c = design.continuous
        with gui.add_folder(f"{c.name} (continuous)"):
            self.hold_checkbox = gui.add_checkbox(
                "Hold link angle",
                initial_value=False,
                hint="PD on the link angle (gravity feed-forward); overrides the current below.",
            )
            self.target_slider = gui.add_slider(
                "Link target [deg]", min=-170.0, max=170.0, step=1.0, initial_value=0.0
            )
            self.current_inputs[c.name] = self._current_slider(c)

        with gui.add_folder("Charts"):
            self.charts = RollingCharts(
                server,
                tuple(u.name for u in sim.units),
                ("Motor current [A]", "Electrical power U I [W]", "Cumulative energy [J]"),
            )
        self._last_chart_s = -np.inf
        self._last_gui_wall = 0.0

        @self.run_button.on_click
        def _(_event) -> None:
            self.set_running(not self.running)

        @self.reset_button.on_click
        def _(_event) -> None:
            self.reset()

        @self.speed_dropdown.on_update
        def _(_event) -> None:
            self.speed = float(self.speed_dropdown.value.rstrip("x"))

        @self.hold_checkbox.on_update
        def _(_event) -> None:
            with sim.lock:
                sim.hold_link = bool(self.hold_checkbox.value)

        @self.target_slider.on_update
        def _(_event) -> None:
            with sim.lock:
                sim.link_target_rad = float(np.radians(self.target_slider.value))

        self.render()

    def _current_slider(self, unit) -> viser.GuiSliderHandle:
        I_nom = float(unit.motor.I_nom)
        slider = self.server.gui.add_slider(
            "Current [A]", min=-I_nom, max=I_nom, step=0.01, initial_value=0.0
        )

        @slider.on_update
        def _(_event) -> None:
            self.sim.set_current(unit.name, float(slider.value))

        return slider

    def _mode_callback(self, unit: str):
        def cb(_event) -> None:
            label = self.mode_inputs[unit].value
            mode = next(k for k, v in MODE_LABELS.items() if v == label)
            self.sim.set_mode(unit, mode)
            self.render()

        return cb

    def set_running(self, running: bool) -> None:
        """Run or pause the simulation clock."""
        self.running = running
        self.run_button.label = "Pause" if running else "Run"
        self.run_button.icon = viser.Icon.PLAYER_PAUSE if running else viser.Icon.PLAYER_PLAY

    def reset(self) -> None:
        """Reset the simulation, the charts and the GUI controls to their initial values."""
        self.sim.reset()
        self.charts.clear()
        self._last_chart_s = -np.inf
        for dd in self.mode_inputs.values():
            dd.value = MODE_LABELS["L"]
        for s in self.current_inputs.values():
            s.value = 0.0
        self.hold_checkbox.value = False
        self.target_slider.value = 0.0
        self.render()

    def render(self, force: bool = True) -> None:
        """Push the present state to the scene, and to the panels (at most :data:`GUI_HZ`
        unless ``force``)."""
        sim = self.sim
        with sim.lock:
            locks = sim.locks.lock_array()
            wind = sim.spring_wind_rad()
            self.scene.update(sim.data.qpos.copy(), locks, wind)
            now = time.perf_counter()
            if not force and now - self._last_gui_wall < 1 / GUI_HZ:
                return
            self._last_gui_wall = now
            self.status.content = status_html(
                sim.time_s,
                self.scene.ct_names,
                locks,
                self.scene.wind_fraction,
                tuple(u.name for u in sim.units),
                sim.energy_J,
            )
            self.ledger.content = ledger_html(sim)
            if sim.time_s - self._last_chart_s >= CHART_PERIOD_S or sim.time_s < self._last_chart_s:
                self._last_chart_s = sim.time_s
                power = sim.current_A * sim.voltage_V
                self.charts.append(sim.time_s, [sim.current_A, power, sim.energy_J])

    def advance(self, wall_dt_s: float) -> None:
        """Simulate ``speed * wall_dt_s`` (at most 0.1 s per call) and render."""
        if self.running:
            sim_dt = min(self.speed * wall_dt_s, 0.1)
            self.sim.step(max(1, int(round(sim_dt / self.sim.dt_s))))
        self.render(force=False)

    def run(self) -> None:
        """Real-time loop at :data:`RENDER_HZ` until :meth:`stop`."""
        last = time.perf_counter()
        while not self._stop.is_set():
            now = time.perf_counter()
            try:
                self.advance(now - last)
            except SimulationDivergedError as e:
                self.reset()
                for client in self.server.get_clients().values():
                    client.add_notification("specta", str(e), color="red", auto_close_seconds=8)
            last = now
            self._stop.wait(max(0.0, 1 / RENDER_HZ - (time.perf_counter() - now)))

    def stop(self) -> None:
        """Make :meth:`run` return."""
        self._stop.set()


def prepare_live(design_arg: str | None):
    """Build the live simulation now (bad designs fail before a port opens).

    Args:
        design_arg: Catalog name or TOML file; None for the reference build.

    Returns:
        ``start(server) -> LiveViewer``.
    """
    design = catalog.REFERENCE_SPECTA if design_arg is None else load_design(design_arg)
    sim = LiveSim(design)

    def start(server: viser.ViserServer) -> LiveViewer:
        return LiveViewer(server, sim)

    return start


__all__ = ["LiveViewer", "ledger_html", "prepare_live"]

"""Live mode: the co-simulation runs inside the viewer and the user drives it from the GUI.

Per CT unit the GUI offers only the three allowed lock states (locked, charging, connected;
spec section 1) and a motor current; the continuous unit takes a current or holds a link
angle (PD on the link with gravity feed-forward; gains are our choice). Reset returns to
rest with every spring unwound and every unit locked. So a user can charge a spring by
hand, lock it, connect it and watch it lift the link while the ledger runs.

The simulation is :mod:`specta_mj.cosim`'s, stepped here one ``mj_step`` at a time: the
same model (:func:`specta_mj.mjcf.build_spec`), the same lock switching
(:class:`specta_mj.locks.LockSwitch`), the same gearbox-efficiency torques (from
``cosim._gearboxes``, i.e. :func:`specta_mj.physics.efficiency_factor`). The live ledger
integrates, per unit, the electrical energy ``h I (R I + k_t w_bar)`` and the Joule loss
``h R I^2`` as :mod:`specta_mj.ledger` does, and shows the spring and link energies.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import mujoco
import numpy as np
import viser

from specta_mj import catalog, cosim, names
from specta_mj import physics as ph
from specta_mj.design import SpectaDesign
from specta_mj.design_io import load_design
from specta_mj.exceptions import ConfigError, SimulationDivergedError
from specta_mj.locks import LockSwitch, reset_all_offsets
from specta_mj.mjcf import joint_dof
from specta_mj.parts import LoadCfg
from specta_mj.viewer.charts import RollingCharts
from specta_mj.viewer.gui import status_html
from specta_mj.viewer.scene import SpectaScene
from specta_mj.viewer.source import model_for

MODE_LABELS = {"L": "L locked (0,0,0)", "C": "C charging (1,1,0)", "D": "D connected (0,1,1)"}
"""GUI labels of the allowed lock states, (psi, lambda, gamma)."""
SPEEDS = ("0.1x", "0.25x", "0.5x", "1x", "2x")
RENDER_HZ = 30.0
CHART_PERIOD_S = 0.1
"""Simulated time between two samples of the live charts (30 s shown) [s]."""


@dataclass(frozen=True, kw_only=True)
class HoldCfg:
    """PD that holds the link angle with the continuous unit (our choice of gains)."""

    kp_N_m_rad: float = 60.0
    """Link stiffness of the hold [N m/rad]."""
    kd_N_m_s_rad: float = 8.0
    """Link damping of the hold [N m s/rad]."""

    def __post_init__(self) -> None:
        for f in ("kp_N_m_rad", "kd_N_m_s_rad"):
            if not getattr(self, f) >= 0:
                raise ConfigError(f, getattr(self, f), ">= 0")


class LiveSim:
    """A SPECTA model stepped on demand with user lock states and currents.

    Args:
        design: The SPECTA build.
        load: The link; default the reference pendulum.
        hold: Gains of the continuous unit's angle hold.
        model_cfg: :class:`specta_mj.mjcf.ModelCfg` fields, e.g. ``{"hysteresis": 0.0}``.
    """

    def __init__(
        self,
        design: SpectaDesign,
        load: LoadCfg | None = None,
        hold: HoldCfg | None = None,
        model_cfg: dict | None = None,
    ) -> None:
        if not isinstance(design, SpectaDesign):
            raise ConfigError("--design", design.name, "a SPECTA design (not a stiff one)")
        self.design, self.load, self.hold = design, load or LoadCfg(), hold or HoldCfg()
        self.model = model_for(design, self.load, model_cfg)
        self.data = mujoco.MjData(self.model)
        self.ix = cosim._index(self.model, design, self.load)
        self.gearboxes = cosim._gearboxes(design, self.ix)
        self.units = [*design.ct_units, design.continuous]
        self.motor_dofs = np.array([u.motor_dof for u in self.ix.units])
        self.motor_acts = np.array([u.motor_act for u in self.ix.units])
        self.link_dof = joint_dof(self.model, names.LINK)
        self.link_qpos = int(self.model.jnt_qposadr[self.model.joint(names.LINK).id])
        self.drum_qpos = np.array(
            [
                self.model.jnt_qposadr[self.model.joint(names.drum(u.name)).id]
                for u in design.ct_units
            ],
            dtype=int,
        )
        self.n_q = design.continuous.gearbox.n * design.output_gearbox.n
        """Continuous motor speed per link speed [-]."""
        self.lock = threading.RLock()
        self.reset()

    @property
    def dt_s(self) -> float:
        """Simulation step [s]."""
        return float(self.model.opt.timestep)

    def reset(self) -> None:
        """At rest, link hanging, springs unwound, every unit locked, currents zero."""
        with self.lock:
            m, d = self.model, self.data
            mujoco.mj_resetData(m, d)
            self.locks = LockSwitch(m, d, self.design)
            for u in self.design.ct_units:
                m.jnt_range[m.joint(names.drum(u.name)).id] = (0.0, u.spring.full_rad)
            reset_all_offsets(m, d)
            m.actuator_biasprm[self.motor_acts, :3] = 0.0  # pure current drive
            self.locks.apply_all({u.name: "L" for u in self.design.ct_units})
            self.current_cmd_A = np.zeros(len(self.units))
            self.hold_link = False
            self.link_target_rad = 0.0
            self.energy_J = np.zeros(len(self.units))
            self.joule_J = np.zeros(len(self.units))
            self.current_A = np.zeros(len(self.units))
            self.voltage_V = np.zeros(len(self.units))
            mujoco.mj_forward(m, d)

    def set_mode(self, unit: str, mode: str) -> None:
        """Switch a CT unit to ``L``, ``C`` or ``D`` (raises LockStateError otherwise)."""
        with self.lock:
            self.locks.apply_all({unit: mode})

    def set_current(self, unit: str, current_A: float) -> None:
        """Command a unit's motor current [A]; clipped to the driver's limits when stepping."""
        names_ = [u.name for u in self.units]
        if unit not in names_:
            raise ConfigError("unit", unit, "one of " + ", ".join(names_))
        with self.lock:
            self.current_cmd_A[names_.index(unit)] = float(current_A)

    def _currents(self) -> np.ndarray:
        I = self.current_cmd_A.copy()
        if self.hold_link:
            # T_link = kp (theta_ref - theta) - kd w + MgL sin(theta_ref), sent through the
            # continuous unit's gearbox and the output gearbox (efficiencies ignored).
            th = self.data.qpos[self.link_qpos]
            w = self.data.qvel[self.link_dof]
            T = (
                self.hold.kp_N_m_rad * (self.link_target_rad - th)
                - self.hold.kd_N_m_s_rad * w
                + self.load.MgL * np.sin(self.link_target_rad)
            )
            I[-1] = T / (self.n_q * self.design.continuous.motor.k_t)
        # The driver's limits: |I| <= I_nom and |U| <= U_max at the present speed, i.e.
        # (-U_max - k_t w) / R <= I <= (U_max - k_t w) / R (as cosim.rollout narrows them).
        w = self.data.qvel[self.motor_dofs]
        hi = np.array([min(u.motor.I_nom, (u.motor.U_max - u.motor.k_t * wi) / u.motor.R)
                       for u, wi in zip(self.units, w, strict=True)])  # fmt: skip
        lo = np.array([max(-u.motor.I_nom, (-u.motor.U_max - u.motor.k_t * wi) / u.motor.R)
                       for u, wi in zip(self.units, w, strict=True)])  # fmt: skip
        return np.clip(I, np.minimum(lo, hi), hi)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` simulation steps, integrating the live ledger."""
        with self.lock:
            m, d = self.model, self.data
            qfc, qv, qa = d.qfrc_constraint, d.qvel, d.qfrc_applied
            kt = np.array([u.motor.k_t for u in self.units])
            for _ in range(n):
                I = self._currents()
                d.ctrl[self.motor_acts] = I
                for src, app, c, kf, kb in self.gearboxes:  # as in cosim.rollout
                    T = c * qfc[src]
                    qa[app] = T * (kf if T * qv[app] >= 0.0 else kb)
                w0 = qv[self.motor_dofs].copy()
                mujoco.mj_step(m, d)
                if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
                    self.reset()
                    raise SimulationDivergedError("the live simulation diverged and was reset")
                I_applied = d.actuator_force[self.motor_acts] / kt
                w_bar = 0.5 * (w0 + qv[self.motor_dofs])
                for i, u in enumerate(self.units):
                    U = ph.motor_voltage(u.motor, I_applied[i], w_bar[i])
                    self.energy_J[i] += self.dt_s * I_applied[i] * U
                    self.joule_J[i] += self.dt_s * ph.joule_loss_W(u.motor, I_applied[i])
                    self.voltage_V[i] = U
                self.current_A = I_applied

    @property
    def time_s(self) -> float:
        """Simulation time [s]."""
        return float(self.data.time)

    def spring_wind_rad(self) -> np.ndarray:
        """(n_ct,) present wind angle of each spring [rad]."""
        return self.data.qpos[self.drum_qpos].copy()

    def spring_energy_J(self) -> np.ndarray:
        """(n_ct,) energy stored in each spring, rising region included [J]."""
        return np.array(
            [
                float(ph.spring_stored_energy_J(u.spring, w, rising_region=True))
                for u, w in zip(self.design.ct_units, self.spring_wind_rad(), strict=True)
            ]
        )

    def link_energy_J(self) -> tuple[float, float]:
        """(potential ``MgL (1 - cos theta)``, kinetic ``J_out w^2 / 2``) of the link [J]."""
        th = float(self.data.qpos[self.link_qpos])
        w = float(self.data.qvel[self.link_dof])
        return self.load.MgL * (1.0 - np.cos(th)), 0.5 * self.load.J_out * w * w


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
            self.hold_checkbox = gui.add_checkbox("Hold link angle", initial_value=False)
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

    def render(self) -> None:
        """Push the present state to the scene and the panels."""
        sim = self.sim
        with sim.lock:
            locks = sim.locks.lock_array()
            wind = sim.spring_wind_rad()
            self.scene.update(sim.data.qpos.copy(), locks, wind)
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
        self.render()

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


__all__ = ["HoldCfg", "LiveSim", "LiveViewer", "ledger_html", "prepare_live"]

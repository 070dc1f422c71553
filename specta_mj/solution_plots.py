"""PNG figures of an optimal solution: unit angles, speeds, torques, currents, lock states and
loss bars SPECTA vs stiff.

Figures are built on matplotlib's Agg canvas directly (no global backend, no display) and
written atomically. Each figure builder returns the :class:`~matplotlib.figure.Figure`, so
callers (and tests) can inspect what is drawn; :func:`write_solution_plots` writes them all.

Angles and speeds are shown on each unit's gearbox output side (motor value / ``n``), where a
CT unit meets its spring drum and the continuous unit meets the output axis. A CT unit's
``torque_N_m`` is its spring torque; what reaches the output axis is ``gamma`` times it.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from specta_mj.exceptions import ConfigError
from specta_mj.fileio import write_bytes_atomic
from specta_mj.parts import TURN
from specta_mj.solution import Solution, UnitSolution, lock_states
from specta_mj.table import has_result, solve_summary

FIGURES = ("angles", "speeds", "torques", "currents", "lock_states", "losses")
"""Names of the PNG files :func:`write_solution_plots` writes (``<name>.png``)."""

LOCK_NAMES = ("psi", "lambda", "gamma")
"""Lock-state components, in the order of :data:`specta_mj.solution.MODE_LOCKS`."""


def _figure(n_rows: int, height: float = 2.0) -> tuple[Figure, list]:
    fig = Figure(figsize=(9, 1.0 + height * n_rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(n_rows, 1, sharex=True, squeeze=False)[:, 0]
    axes[-1].set_xlabel("time [s]")
    return fig, list(axes)


def _cfg(sol: Solution, u: UnitSolution):
    if u.kind == "continuous":
        return sol.design.continuous
    return next(c for c in sol.design.ct_units if c.name == u.name)


def _title(u: UnitSolution) -> str:
    return f"{u.name} ({'CT, ' + u.schedule if u.kind == 'ct' else u.kind})"


def spring_axis_torque(sol: Solution, u: UnitSolution) -> np.ndarray:
    """Torque CT unit ``u``'s spring puts on the output axis, ``gamma * T_i``, per interval
    [N m] (``torque_N_m`` of a CT unit is its spring torque ``T_i``)."""
    return interval_locks(sol, u.schedule)[:, 2] * u.torque_N_m


def interval_locks(sol: Solution, schedule: str) -> np.ndarray:
    """(N1 - 1, 3) lock state (psi, lambda, gamma) of every interval, from the schedule."""
    locks = lock_states(schedule)
    mid = 0.5 * (sol.t[1:] + sol.t[:-1])
    seg = np.searchsorted(sol.segment_edges_s, mid, side="right") - 1
    return locks[np.clip(seg, 0, len(locks) - 1)]


def angles_figure(sol: Solution) -> Figure:
    """Link angle, and per unit the gearbox-output angle and the spring wind [turns]."""
    fig, axes = _figure(1 + len(sol.units))
    axes[0].plot(sol.t, np.degrees(sol.link["theta_rad"]), color="k", label="link")
    axes[0].set_ylabel("link [deg]")
    for ax, u in zip(axes[1:], sol.units, strict=True):
        cfg = _cfg(sol, u)
        ax.plot(sol.t, u.motor_angle_rad / cfg.gearbox.n / TURN, label="gearbox output")
        if u.spring_wind_rad is not None:
            ax.plot(sol.t, u.spring_wind_rad / TURN, label="spring wind")
            ax.axhline(cfg.spring.rising_turns, color="grey", ls=":", lw=0.8)
            ax.axhline(cfg.spring.full_turns, color="grey", ls="--", lw=0.8)
        ax.set_ylabel("[turns]")
        ax.set_title(_title(u), loc="left", fontsize=9)
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle("angles (dotted: end of rising region, dashed: fully wound)", fontsize=10)
    return fig


def speeds_figure(sol: Solution) -> Figure:
    """Per unit the motor speed [rad/s] with its data-sheet limit (dashed)."""
    fig, axes = _figure(len(sol.units))
    for ax, u in zip(axes, sol.units, strict=True):
        w_max = _cfg(sol, u).motor.w_max
        ax.plot(sol.t, u.motor_speed_rad_s, label="motor")
        for sign in (-1, 1):
            ax.axhline(sign * w_max, color="grey", ls="--", lw=0.8)
        ax.set_ylabel("[rad/s]")
        ax.set_title(_title(u), loc="left", fontsize=9)
    fig.suptitle("motor speeds (dashed: speed limit)", fontsize=10)
    return fig


def torques_figure(sol: Solution) -> Figure:
    """Per CT unit its spring torque and the part of it on the output axis (``gamma T_i``),
    for the continuous unit its gearbox-output torque; last panel the axis torque of all
    units together [N m]."""
    fig, axes = _figure(len(sol.units) + 1)
    for ax, u in zip(axes[:-1], sol.units, strict=True):
        cfg = _cfg(sol, u)
        if u.kind == "ct":
            ax.stairs(u.torque_N_m, sol.t, label="spring T_i", baseline=None)
            ax.stairs(spring_axis_torque(sol, u), sol.t, label="on the axis", baseline=None)
        else:
            ax.stairs(u.torque_N_m, sol.t, label="gearbox output", baseline=None)
        if np.isfinite(cfg.gearbox.T_max):
            for sign in (-1, 1):
                ax.axhline(sign * cfg.gearbox.T_max, color="grey", ls="--", lw=0.8)
        ax.set_ylabel("[N m]")
        ax.set_title(_title(u), loc="left", fontsize=9)
        ax.legend(loc="upper right", fontsize=8)
    ax = axes[-1]
    ax.stairs(sol.output_gearbox["axis_torque_N_m"], sol.t, label="output axis", baseline=None)
    ax.set_ylabel("[N m]")
    ax.set_title("output axis (input of the output gearbox)", loc="left", fontsize=9)
    fig.suptitle("torques (dashed: gearbox T_max)", fontsize=10)
    return fig


def currents_figure(sol: Solution) -> Figure:
    """Per unit the motor current [A] and voltage [V] (held per interval) with their limits."""
    fig, axes = _figure(len(sol.units))
    for ax, u in zip(axes, sol.units, strict=True):
        motor = _cfg(sol, u).motor
        ax.stairs(u.current_A, sol.t, label="current [A]", baseline=None)
        ax.stairs(u.voltage_V, sol.t, label="voltage [V]", baseline=None)
        for sign in (-1, 1):
            ax.axhline(sign * motor.I_nom, color="C0", ls="--", lw=0.8)
            ax.axhline(sign * motor.U_max, color="C1", ls="--", lw=0.8)
        ax.set_title(_title(u), loc="left", fontsize=9)
        ax.legend(loc="upper right", fontsize=8)
    fig.suptitle("motor currents and voltages (dashed: I_nom, U_max)", fontsize=10)
    return fig


def lock_states_figure(sol: Solution) -> Figure:
    """Per CT unit psi, lambda, gamma over time (stacked 0/1 traces), mode letters on top."""
    ct = [u for u in sol.units if u.kind == "ct"]
    fig, axes = _figure(max(1, len(ct)), height=1.6)
    edges = sol.segment_edges_s
    for ax, u in zip(axes, ct, strict=False):
        locks = lock_states(u.schedule)
        for j, name in enumerate(LOCK_NAMES):
            offset = 1.5 * (2 - j)
            y = np.append(locks[:, j], locks[-1, j])
            ax.step(edges, offset + y, where="post", label=name)
        for k, letter in enumerate(u.schedule):
            ax.text(0.5 * (edges[k] + edges[k + 1]), 4.3, letter, ha="center", fontsize=9)
        ax.set_yticks([3.5, 2.0, 0.5], ["psi", "lambda", "gamma"])
        ax.set_ylim(-0.3, 4.9)
        ax.set_title(u.name, loc="left", fontsize=9)
    if not ct:
        axes[0].text(0.5, 0.5, "no CT units", ha="center", transform=axes[0].transAxes)
    fig.suptitle("lock states (L locked, C charging, D connected)", fontsize=10)
    return fig


LOSS_BARS = (("Joule", "joule_J"), ("friction", "friction_J"), ("gearing", "gearing_J"))


def losses_figure(sol: Solution) -> Figure:
    """Loss bars SPECTA (stacked per unit, output gearbox in gearing) vs stiff, and the total
    electrical energy of both (recuperation counted) [J]."""
    s = solve_summary(sol)
    fig = Figure(figsize=(8, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    x = np.arange(len(LOSS_BARS))
    width = 0.38
    bottom = np.zeros(len(x))
    for u in s["specta"]["units"]:
        h = np.array([u[key] for _, key in LOSS_BARS])
        ax.bar(x - width / 2, h, width, bottom=bottom, label=f"SPECTA {u['name']}")
        bottom += h
    og = np.zeros(len(x))
    og[-1] = s["specta"]["output_gearbox_J"]
    ax.bar(x - width / 2, og, width, bottom=bottom, label="SPECTA output gearbox")
    e = len(x)
    ax.bar(e - width / 2, s["specta"]["energy_J"], width, color="0.75", hatch="//",
           label="SPECTA total")  # fmt: skip
    st = s["stiff"]
    stiff_h = [st[key] for _, key in LOSS_BARS] + [st["energy_J"]]
    ax.bar(np.arange(e + 1) + width / 2, stiff_h, width, color="0.45", label="stiff")
    ax.set_xticks(np.arange(e + 1), [label for label, _ in LOSS_BARS] + ["electrical energy"])
    ax.set_ylabel("[J]")
    ax.axhline(0, color="k", lw=0.6)
    ax.legend(fontsize=8)
    task = sol.task
    ax.set_title(
        f"losses SPECTA (left) vs stiff (right), theta_level {task.theta_level_deg:g} deg, "
        f"dtheta {task.dtheta_deg:g} deg, MgL {task.load.MgL:g} N m",
        fontsize=10,
    )
    return fig


_BUILDERS = {
    "angles": angles_figure,
    "speeds": speeds_figure,
    "torques": torques_figure,
    "currents": currents_figure,
    "lock_states": lock_states_figure,
    "losses": losses_figure,
}


def write_solution_plots(sol: Solution, out_dir: str | Path, dpi: int = 110) -> list[Path]:
    """Write every figure of :data:`FIGURES` as ``out_dir/<name>.png``; returns the paths.

    Raises:
        ConfigError: the solution carries no result (infeasible or failed).
    """
    if not has_result(sol):
        raise ConfigError(
            "solution.status", sol.status, '"optimal" or "suboptimal" (nothing to plot)'
        )
    out = Path(out_dir)
    paths = []
    for name in FIGURES:
        buf = io.BytesIO()
        _BUILDERS[name](sol).savefig(buf, format="png", dpi=dpi)
        path = out / f"{name}.png"
        write_bytes_atomic(path, buf.getvalue())
        paths.append(path)
    return paths

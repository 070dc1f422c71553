"""The study's non-map figures: loss bars, sensitivity curves, working-point histories.

Written through :func:`specta_mj.study.figures.write_figures` (PNG + PDF each).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Patch

from specta_mj.exceptions import SolutionFormatError
from specta_mj.study.figures import _h_tag, _save
from specta_mj.study.plan import TASK_AXES
from specta_mj.study.slices import WORKING_POINTS, Study, nearest_point, row_at
from specta_mj.study.store import StudyStore, is_solved

LOSS_COLORS = {"joule_J": "tab:red", "friction_J": "tab:orange", "gearing_J": "tab:blue"}
SHARED_LOSSES = {"output_gearbox_J": "tab:purple", "hysteresis_J": "tab:green"}
"""SPECTA losses outside the units (``specta_<kind>``), drawn as one more bar."""
SHARED_BAR = "output gb\n+ springs"
MODE_LEVEL = {"L": 0, "C": 1, "D": 2}
"""Plot level of each lock mode: locked, charging, connected."""


def working_points(study: Study, points=WORKING_POINTS) -> list[tuple]:
    """The grid points nearest to the requested (theta_level, dtheta), deduplicated."""
    out = []
    for th, dth in points:
        p = nearest_point(study, th, dth)
        if p not in out:
            out.append(p)
    return out


def _value(r, col: str) -> float:
    if r is None or col not in r or r[col] is None:
        return np.nan
    try:
        return float(r[col])
    except (TypeError, ValueError):
        return np.nan


def loss_bars(study: Study, out: Path, points=WORKING_POINTS) -> list[Path]:
    """Stacked Joule / friction / gearing bars per unit and for the stiff twin, per point,
    plus SPECTA's output gearbox and spring hysteresis losses as one more bar."""
    wps = working_points(study, points)
    fig, axs = plt.subplots(
        1, len(wps), figsize=(6.5 * len(wps), 4.5), squeeze=False, constrained_layout=True
    )
    for ax, (th, dth) in zip(axs[0], wps, strict=True):
        ticks, labels, x = [], [], 0.0
        for h in study.values["hysteresis"]:
            fixed = {**study.reference(), "hysteresis": h, "theta_level_deg": th, "dtheta_deg": dth}
            r = row_at(study, fixed)
            ok = r is not None and is_solved(r["status"])
            for name in [*(study.units if ok else []), *([SHARED_BAR] if ok else []), "stiff"]:
                bottom = 0.0
                kinds = SHARED_LOSSES if name == SHARED_BAR else LOSS_COLORS
                for kind, color in kinds.items():
                    col = (
                        f"stiff_{kind}"
                        if name == "stiff"
                        else f"specta_{kind}"
                        if name == SHARED_BAR
                        else f"{name}.{kind}"
                    )
                    val = np.nan_to_num(_value(r, col))
                    ax.bar(x, val, bottom=bottom, color=color, width=0.8)
                    bottom += val
                ticks.append(x)
                labels.append(f"{name}\nh={h:g}")
                x += 1.0
            if not ok:
                why = "not computed" if r is None else f"SPECTA {r['status']}"
                ax.annotate(
                    why,
                    (x - 1, 0),
                    xytext=(0, 20),
                    textcoords="offset points",
                    color="red",
                    fontsize=8,
                    ha="center",
                )
            x += 0.6
        ax.set_xticks(ticks, labels, fontsize=7)
        ax.set_ylabel("loss over the task [J]")
        ax.set_title(f"theta_level {th} deg, dtheta {dth} deg")
    colors = {**LOSS_COLORS, **SHARED_LOSSES}
    handles = [
        Patch(color=c, label=k.removesuffix("_J").replace("_", " ")) for k, c in colors.items()
    ]
    axs[0][-1].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1))
    return _save(fig, out, "losses")


def sensitivity(study: Study, out: Path, points=WORKING_POINTS) -> list[Path]:
    """SPECTA and stiff energy against every swept non-task axis with several values."""
    paths = []
    wps = working_points(study, points)
    for axis in study.axes:
        vals = [v for v in study.values[axis] if v is not None]
        if axis in TASK_AXES or axis == "hysteresis" or len(vals) < 2:
            continue
        numeric = all(isinstance(v, int | float) for v in vals)
        xs = [float(v) for v in vals] if numeric else list(range(len(vals)))
        fig, axs = plt.subplots(
            1, len(wps), figsize=(6 * len(wps), 4), squeeze=False, constrained_layout=True
        )
        for ax, (th, dth) in zip(axs[0], wps, strict=True):
            marked = False
            for n_h, h in enumerate(study.values["hysteresis"]):
                s, k, failed, missing = [], [], [], []
                for x, v in zip(xs, vals, strict=True):
                    fixed = {
                        **study.reference(),
                        axis: v,
                        "hysteresis": h,
                        "theta_level_deg": th,
                        "dtheta_deg": dth,
                    }
                    r = row_at(study, fixed)
                    ok = r is not None and is_solved(r["status"])
                    s.append(_value(r, "specta_energy_J") if ok else np.nan)
                    k.append(_value(r, "stiff_energy_J"))
                    (missing if r is None else failed if not ok else []).append(x)
                ax.plot(xs, s, "o-", label=f"SPECTA h={h:g}")
                if n_h == 0:  # the stiff twin has no spring: one curve
                    ax.plot(xs, k, "s--", color="k", label="stiff")
                ax.plot(failed, [0] * len(failed), "x", color="red", label=None)
                ax.plot(missing, [0] * len(missing), "o", mfc="none", color="0.5")
                marked = marked or bool(failed or missing)
            ax.text(
                0.01,
                0.01,
                "red x at 0: SPECTA failed; open circle: not computed" if marked else "",
                transform=ax.transAxes,
                fontsize=7,
                color="0.3",
            )
            if not numeric:
                ax.set_xticks(xs, [str(v) for v in vals], rotation=20, fontsize=8)
            ax.set_xlabel(axis)
            ax.set_ylabel("electrical energy [J]")
            ax.set_title(f"theta_level {th} deg, dtheta {dth} deg")
            ax.legend(fontsize=8)
        tag = axis.replace(".", "_").replace("+", "_")
        paths += _save(fig, out, f"sensitivity_{tag}")
    return paths


def histories(study: Study, out: Path, points=WORKING_POINTS) -> list[Path]:
    """Angle, motor speed, torque, wind and lock-state histories at the working points."""
    from specta_mj.solution import load_solution

    store = StudyStore(study.root)
    paths = []
    for th, dth in working_points(study, points):
        for h in study.values["hysteresis"]:
            fixed = {**study.reference(), "hysteresis": h, "theta_level_deg": th, "dtheta_deg": dth}
            r = row_at(study, fixed)
            if r is None or not is_solved(r["status"]):
                continue
            try:
                sol = load_solution(store.solution_path(r["key"]))
            except SolutionFormatError:
                continue
            paths += _save(
                _history_figure(sol, th, dth, h), out, f"histories_{th}_{dth}_h{_h_tag(h)}"
            )
    return paths


def _history_figure(sol, th, dth, h):
    fig, axs = plt.subplots(5, 1, figsize=(9, 11), sharex=True, constrained_layout=True)
    t = sol.t
    tm = 0.5 * (t[1:] + t[:-1])
    axs[0].plot(t, np.degrees(sol.link["theta_rad"]), "k")
    axs[0].set_ylabel("link angle [deg]")
    for u in sol.units:
        axs[1].plot(t, u.motor_speed_rad_s, label=u.name)
        axs[2].plot(tm, u.torque_N_m, label=u.name)
        if u.kind == "ct" and u.spring_wind_rad is not None:
            axs[3].plot(t, u.spring_wind_rad / (2 * np.pi), label=u.name)
            levels = [MODE_LEVEL[c] for c in u.schedule]
            edges = sol.segment_edges_s
            if len(levels) == len(edges) - 1:
                axs[4].step(edges, [*levels, levels[-1]], where="post", label=u.name)
    axs[1].set_ylabel("motor speed [rad/s]")
    axs[2].set_ylabel("torque at gearbox out [N m]")
    axs[3].set_ylabel("spring wind [turns]")
    axs[4].set_yticks([0, 1, 2], ["L locked", "C charging", "D connected"])
    axs[4].set_xlabel("time [s]")
    for ax in axs[1:]:
        ax.legend(fontsize=8, loc="upper right")
    fig.suptitle(
        f"theta_level {th} deg, dtheta {dth} deg, hysteresis {h:g}: "
        f"E = {sol.totals.get('energy_J', np.nan):.2f} J"
    )
    return fig

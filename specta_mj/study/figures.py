"""The study's figures (matplotlib, each written as PNG and PDF into ``DIR/figures``).

* ``energy_map_h<h>``: SPECTA energy, stiff energy and the gain (stiff - SPECTA, zero contour
  drawn) over theta_level x dtheta, one figure per hysteresis value;
* ``hysteresis_diff_h<h>``: SPECTA energy ideal minus with hysteresis ``h`` (spec "case 2");
* ``recruited_h<h>``: which CT units the optimiser connects to the output;
* ``losses``: Joule / friction / gearing per unit at the working points, with the stiff twin;
* ``sensitivity_<axis>``: energies against MgL, a ``--set`` parameter or the design;
* ``histories_<theta>_<dtheta>_h<h>``: angle, speed, torque and lock states of each unit.

Missing points (not computed yet) are hatched; failed points carry a red cross. Energies are
the electrical energy with recuperation (``energy_J``) unless ``no_regen`` is asked for.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

from specta_mj.study.slices import (  # noqa: E402
    WORKING_POINTS,
    MapGrid,
    Study,
    map_grid,
)
from specta_mj.study.store import SOLVED  # noqa: E402


def _edges(x: np.ndarray) -> np.ndarray:
    if len(x) == 1:
        return np.array([x[0] - 0.5, x[0] + 0.5])
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate([[2 * x[0] - mid[0]], mid, [2 * x[-1] - mid[-1]]])


def _save(fig, out: Path, stem: str) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{stem}.png", out / f"{stem}.pdf"]
    for p in paths:
        fig.savefig(p, dpi=130, bbox_inches="tight")
    plt.close(fig)
    return paths


def _h_tag(h: float) -> str:
    return f"{float(h):g}".replace(".", "p")


def draw_map(
    ax,
    grid: MapGrid,
    label: str,
    cmap: str = "viridis",
    zero_contour: bool = False,
    symmetric: bool = False,
):
    """Colour map of ``grid`` on ``ax``; missing cells hatched, failed cells crossed.

    ``symmetric`` centres the colour scale on 0; ``zero_contour`` also draws the 0 level.
    """
    xe, ye = _edges(grid.theta_level_deg), _edges(grid.dtheta_deg)
    z = np.ma.masked_invalid(grid.value.T)
    kw = {}
    if (symmetric or zero_contour) and np.isfinite(grid.value).any():
        m = np.nanmax(np.abs(grid.value)) or 1.0
        kw = {"vmin": -m, "vmax": m}
    mesh = ax.pcolormesh(xe, ye, z, cmap=cmap, shading="flat", **kw)
    plt.colorbar(mesh, ax=ax, label=label)
    if zero_contour and (np.isfinite(grid.value).sum() >= 4) and min(grid.value.shape) >= 2:
        vals = grid.value
        if np.nanmin(vals) < 0 < np.nanmax(vals):
            cs = ax.contour(grid.theta_level_deg, grid.dtheta_deg, vals.T, levels=[0.0], colors="k")
            ax.clabel(cs, fmt="gain 0")
    mark_cells(ax, grid)
    return mesh


def mark_cells(ax, grid: MapGrid) -> None:
    """Hatch the cells not computed, cross the failed ones, label the axes."""
    xe, ye = _edges(grid.theta_level_deg), _edges(grid.dtheta_deg)
    for i, th in enumerate(grid.theta_level_deg):
        for j, dth in enumerate(grid.dtheta_deg):
            w, h = xe[i + 1] - xe[i], ye[j + 1] - ye[j]
            if grid.missing[i, j]:
                ax.add_patch(
                    Rectangle((xe[i], ye[j]), w, h, fill=False, hatch="///", ec="0.6", lw=0)
                )
            elif grid.failed[i, j]:
                ax.plot(th, dth, "x", color="red", ms=6, mew=1.5)
    ax.set_xlabel("theta_level [deg]")
    ax.set_ylabel("dtheta [deg]")


def _marks_note(*grids: MapGrid) -> str:
    """Legend of the cell marks, only when some cell is marked."""
    if any(g.missing.any() for g in grids) or any(g.failed.any() for g in grids):
        return "\n(hatched: not computed; red x: SPECTA failed)"
    return ""


def energy_maps(study: Study, out: Path, no_regen: bool = False) -> list[Path]:
    """SPECTA, stiff and gain maps, one figure per hysteresis value."""
    suffix = "energy_no_regen_J" if no_regen else "energy_J"
    paths = []
    for h in study.values["hysteresis"]:
        fixed = {**study.reference(), "hysteresis": h}
        fig, axs = plt.subplots(1, 3, figsize=(16, 4.2), constrained_layout=True)
        s = map_grid(study, f"specta_{suffix}", fixed)
        k = map_grid(study, f"stiff_{suffix}", fixed)
        g = map_grid(study, f"gain_{suffix}", fixed)
        draw_map(axs[0], s, "SPECTA energy [J]")
        draw_map(axs[1], k, "stiff energy [J]")
        draw_map(axs[2], g, "stiff - SPECTA [J]", cmap="RdBu", zero_contour=True)
        axs[0].set_title("SPECTA")
        axs[1].set_title("stiff equivalent")
        axs[2].set_title("gain (SPECTA better where > 0)")
        fig.suptitle(
            f"electrical energy, hysteresis {h:g}, {_fixed_text(fixed)}{_marks_note(s, g)}"
        )
        paths += _save(fig, out, f"energy_map_h{_h_tag(h)}{'_noregen' if no_regen else ''}")
    return paths


def _fixed_text(fixed: dict) -> str:
    return ", ".join(f"{a} {v}" for a, v in fixed.items() if a != "hysteresis")


def hysteresis_maps(study: Study, out: Path) -> list[Path]:
    """SPECTA energy ideal minus hysteresis for every non-zero hysteresis value."""
    hs = study.values["hysteresis"]
    if len(hs) < 2:
        return []
    ref = study.reference()
    ideal = map_grid(study, "specta_energy_J", {**ref, "hysteresis": hs[0]})
    paths = []
    for h in hs[1:]:
        hyst = map_grid(study, "specta_energy_J", {**ref, "hysteresis": h})
        diff = MapGrid(
            theta_level_deg=ideal.theta_level_deg,
            dtheta_deg=ideal.dtheta_deg,
            value=ideal.value - hyst.value,
            failed=ideal.failed | hyst.failed,
            missing=ideal.missing | hyst.missing,
        )
        fig, ax = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
        draw_map(ax, diff, f"E(h={hs[0]:g}) - E(h={h:g}) [J]", cmap="RdBu", symmetric=True)
        ax.set_title(f"SPECTA: ideal minus {100 * h:g} % hysteresis springs{_marks_note(diff)}")
        paths += _save(fig, out, f"hysteresis_diff_h{_h_tag(h)}")
    return paths


def _recruited_label(value) -> str:
    return value if isinstance(value, str) and value else "none"


def recruited_maps(study: Study, out: Path) -> list[Path]:
    """Categorical map of the set of recruited CT units, one per hysteresis value."""
    if "recruited" not in study.df:
        return []
    paths = []
    for h in study.values["hysteresis"]:
        fixed = {**study.reference(), "hysteresis": h}
        rows = study.select(**fixed)
        ok = rows[rows.status.isin(SOLVED)]
        found = {_recruited_label(r) for r in ok["recruited"]}
        labels = sorted(found, key=lambda s: (s != "none", len(s), s))
        code = {lab: i for i, lab in enumerate(labels)}
        grid = map_grid(study, "n_recruited", fixed)
        grid.value[:] = np.nan
        th, dth = grid.theta_level_deg, grid.dtheta_deg
        for _, r in ok.iterrows():
            i = int(np.argmin(np.abs(th - float(r.theta_level_deg))))
            j = int(np.argmin(np.abs(dth - float(r.dtheta_deg))))
            grid.value[i, j] = code[_recruited_label(r.recruited)]
        fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
        cmap = plt.get_cmap("tab10", max(len(labels), 1))
        xe, ye = _edges(th), _edges(dth)
        ax.pcolormesh(
            xe,
            ye,
            np.ma.masked_invalid(grid.value.T),
            cmap=cmap,
            vmin=-0.5,
            vmax=max(len(labels), 1) - 0.5,
            shading="flat",
        )
        mark_cells(ax, grid)
        ax.legend(
            handles=[Patch(color=cmap(code[lab]), label=lab) for lab in labels],
            title="CT units connected",
            loc="upper left",
            bbox_to_anchor=(1.01, 1),
        )
        ax.set_title(f"recruited CT units, hysteresis {h:g}{_marks_note(grid)}")
        paths += _save(fig, out, f"recruited_h{_h_tag(h)}")
    return paths


def write_figures(root: str | Path, out: str | Path | None = None, points=WORKING_POINTS):
    """Every figure of the study in ``out`` (default ``DIR/figures``); returns the paths.

    Raises:
        SolutionFormatError: ``root`` is not a study folder.
    """
    from specta_mj.study import curves
    from specta_mj.study.slices import load_study

    study = load_study(str(root))
    out = Path(out) if out is not None else Path(root) / "figures"
    if study.df.empty:
        return []
    paths = energy_maps(study, out)
    paths += energy_maps(study, out, no_regen=True)
    paths += hysteresis_maps(study, out)
    paths += recruited_maps(study, out)
    paths += curves.loss_bars(study, out, points)
    paths += curves.sensitivity(study, out, points)
    paths += curves.histories(study, out, points)
    return paths

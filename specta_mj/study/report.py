"""The study's Markdown report: grid, maps, working-point tables, recruitment, failures.

``write_report(DIR)`` writes the figures (:func:`~specta_mj.study.figures.write_figures`)
and ``DIR/report.md`` linking them. Every number in it is read from the stored points.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from specta_mj.fileio import write_bytes_atomic
from specta_mj.study.curves import working_points
from specta_mj.study.figures import write_figures
from specta_mj.study.plan import TASK_AXES
from specta_mj.study.slices import LOSS_KINDS, WORKING_POINTS, Study, load_study, row_at
from specta_mj.study.store import SOLVED, is_solved

MAX_FAILURES_LISTED = 40


def _f(x, nd: int = 2) -> str:
    try:
        x = float(x)
    except (TypeError, ValueError):
        return "-"
    return "-" if not np.isfinite(x) else f"{x:.{nd}f}"


def _table(header: list[str], rows: list[list]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out + [""]


def _counts(study: Study) -> tuple[int, int, int]:
    df = study.df
    ok = int(df.status.isin(SOLVED).sum()) if len(df) else 0
    planned = set(study.plan["key"]) if "key" in study.plan else set()
    missing = len(planned - set(df["key"])) if len(df) else len(planned)
    return ok, len(df) - ok, missing


def _suboptimal_note(study: Study) -> str:
    n = int((study.df.status == "suboptimal").sum()) if len(study.df) else 0
    if not n:
        return ""
    gap = study.df.get("specta_bound_gap_J")
    worst = f", largest gap to the lower bound {_f(gap.max())} J" if gap is not None else ""
    return f" {n} solved points are suboptimal (NLP budget reached{worst})."


def _grid_section(study: Study) -> list[str]:
    rows = []
    for a in study.axes:
        vals = study.values[a]
        shown = ", ".join(str(v) for v in vals[:12]) + (" ..." if len(vals) > 12 else "")
        rows.append([f"`{a}`", len(vals), shown])
    ref = ", ".join(f"`{a}` = {v}" for a, v in study.reference().items())
    return [
        "## Grid",
        "",
        *_table(["axis", "values", ""], rows),
        f"Maps hold the other axes at: {ref} (see `specta_mj/study/slices.py`).",
        "",
    ]


def _gain_summary(study: Study, h) -> str:
    rows = study.select(**study.reference(), hysteresis=h)
    ok = rows[rows.status.isin(SOLVED)]
    if ok.empty:
        return "No solved point in this slice."
    g = ok["gain_energy_J"].astype(float)
    best = ok.loc[g.idxmax()]
    return (
        f"SPECTA needs less energy than the stiff equivalent at {int((g > 0).sum())} of "
        f"{len(ok)} solved points; gain from {_f(g.min())} J to {_f(g.max())} J (best at "
        f"theta_level {best.theta_level_deg}, dtheta {best.dtheta_deg}: "
        f"{_f(best.specta_energy_J)} J vs {_f(best.stiff_energy_J)} J)."
    )


WHY_HEAD = ["Joule", "friction", "gearing", "output gearbox", "spring hysteresis", "all losses"]


def loss_differences(r, units: list[str]) -> list[float]:
    """Stiff minus SPECTA per loss kind [J] (> 0: SPECTA loses less there); see WHY_HEAD.

    The stiff twin has no output gearbox and no spring, so those enter with SPECTA's sign.
    """
    out = []
    for kind in LOSS_KINDS:
        specta = sum(float(r.get(f"{u}.{kind}", 0.0) or 0.0) for u in units)
        out.append(float(r[f"stiff_{kind}"]) - specta)
    for col in ("specta_output_gearbox_J", "specta_hysteresis_J"):
        val = r.get(col)
        out.append(-float(val) if val is not None and val == val else 0.0)
    return [*out, sum(out)]


def _working_section(study: Study, points) -> list[str]:
    units = study.units
    head = [
        "theta_level",
        "dtheta",
        "h",
        "SPECTA E [J]",
        "no regen [J]",
        "stiff E [J]",
        "gain [J]",
        "gain [%]",
        "recruited",
        "schedules",
    ]
    rows, loss_rows, why_rows = [], [], []
    for th, dth in working_points(study, points):
        for h in study.values["hysteresis"]:
            fixed = {**study.reference(), "hysteresis": h, "theta_level_deg": th, "dtheta_deg": dth}
            r = row_at(study, fixed)
            if r is None:
                rows.append([th, dth, h, "not computed", *["-"] * 6])
                continue
            if not is_solved(r["status"]):
                rows.append(
                    [
                        th,
                        dth,
                        h,
                        f"{r['status']}: {r['message']}",
                        "-",
                        _f(r.get("stiff_energy_J")),
                        *["-"] * 4,
                    ]
                )
                continue
            sched = " ".join(
                f"{u}:{r.get(f'{u}.schedule')}"
                for u in units
                if isinstance(r.get(f"{u}.schedule"), str)
            )
            rows.append(
                [
                    th,
                    dth,
                    h,
                    _f(r.get("specta_energy_J")),
                    _f(r.get("specta_energy_no_regen_J")),
                    _f(r.get("stiff_energy_J")),
                    _f(r.get("gain_energy_J")),
                    _f(r.get("gain_pct"), 1),
                    r.get("recruited") or "none",
                    f"`{sched}`",
                ]
            )
            why_rows.append([th, dth, h, *(_f(x) for x in loss_differences(r, units))])
            for name in [*units, "stiff"]:
                cols = [f"stiff_{k}" if name == "stiff" else f"{name}.{k}" for k in LOSS_KINDS]
                vals = [float(r.get(c, np.nan)) for c in cols]
                loss_rows.append(
                    [th, dth, h, name, *(_f(v, 3) for v in vals), _f(np.nansum(vals), 3)]
                )
    return [
        "## Working points",
        "",
        *_table(head, rows),
        "Loss breakdown [J] (spec 'loss decomposition'; stiff = the stiff equivalent):",
        "",
        *_table(
            ["theta_level", "dtheta", "h", "unit", "Joule", "friction", "gearing", "sum"], loss_rows
        ),
        "![losses](figures/losses.png)",
        "",
        "Where the difference comes from: stiff minus SPECTA per loss [J] (> 0: SPECTA loses "
        "less; the stiff twin has no output gearbox and no spring):",
        "",
        *_table(["theta_level", "dtheta", "h", *WHY_HEAD], why_rows),
    ]


def _recruit_section(study: Study) -> list[str]:
    if "recruited" not in study.df:
        return []
    out = ["## Recruited CT units", ""]
    for h in study.values["hysteresis"]:
        rows = study.select(**study.reference(), hysteresis=h)
        ok = rows[rows.status.isin(SOLVED)]
        counts = ok["recruited"].fillna("").replace("", "none").value_counts()
        out += [f"Hysteresis {h:g}:", ""]
        out += _table(
            ["units connected to the output", "points"], [[k, v] for k, v in counts.items()]
        )
        out += [f"![recruited](figures/recruited_h{_tag(h)}.png)", ""]
    return out


def _tag(h) -> str:
    return f"{float(h):g}".replace(".", "p")


def _failures(study: Study) -> list[str]:
    bad = study.df[~study.df.status.isin(SOLVED)] if len(study.df) else study.df
    if bad.empty:
        return []
    cols = [a for a in study.axes if a in TASK_AXES or len(study.values[a]) > 1]
    rows = [
        [*(r[c] for c in cols), r.status, str(r.message).replace("|", "/")[:160]]
        for _, r in bad.head(MAX_FAILURES_LISTED).iterrows()
    ]
    more = len(bad) - len(rows)
    return ["## Failed points", "", *_table([*cols, "status", "reason"], rows)] + (
        [f"... and {more} more (see results.csv).", ""] if more > 0 else []
    )


def write_report(root: str | Path, points=WORKING_POINTS) -> Path:
    """Write the figures and ``DIR/report.md``; returns the report's path.

    Raises:
        SolutionFormatError: ``root`` is not a study folder.
    """
    root = Path(root)
    figures = {p.name for p in write_figures(root, points=points)}
    study = load_study(str(root))
    ok, failed, missing = _counts(study)
    lines = [
        f"# SPECTA design study: `{root.name}`",
        "",
        f"Written {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} from {ok + failed} "
        f"stored points: {ok} solved, {failed} failed, {missing} planned but not computed."
        + _suboptimal_note(study),
        "Energies are electrical, recuperation counted negative; the no-regen figures clamp "
        "it at zero.",
        "",
        *_grid_section(study),
        "## Energy maps",
        "",
    ]
    for h in study.values["hysteresis"]:
        lines += [f"### Hysteresis {h:g}", "", _gain_summary(study, h), ""]
        for stem in (f"energy_map_h{_tag(h)}", f"energy_map_h{_tag(h)}_noregen"):
            if f"{stem}.png" in figures:
                lines += [f"![{stem}](figures/{stem}.png)", ""]
    for h in study.values["hysteresis"][1:]:
        lines += [f"![hysteresis](figures/hysteresis_diff_h{_tag(h)}.png)", ""]
    lines += _working_section(study, points)
    lines += [
        f"![{n}](figures/{n})"
        for n in sorted(figures)
        if n.startswith("histories") and n.endswith(".png")
    ] + [""]
    lines += _recruit_section(study)
    sens = sorted(n for n in figures if n.startswith("sensitivity") and n.endswith(".png"))
    if sens:
        lines += ["## Sensitivity", "", *[f"![{n}](figures/{n})" for n in sens], ""]
    lines += _failures(study)
    path = root / "report.md"
    write_bytes_atomic(path, "\n".join(lines).encode())
    return path

"""The result of ``specta solve``: one summary dict (the ``--json`` object) and its text table.

Both views are built from the same :func:`solve_summary`, so the table and the JSON can never
disagree. Figures are sums of the per-unit ledgers of the solution (spec "loss
decomposition"); the output gearbox's loss is reported on its own line and, as the issue
asks, included in SPECTA's ``gearing_J``:

.. math:: E_{gearing} = \\sum_i E_{gearing,i} + E_{gearing,out}

A solution without a result (infeasible, failed) yields only ``status``, ``reason``,
``solve_time_s`` and ``nlp_count``: never a number that looks like a result.
"""

from __future__ import annotations

import math

from specta_mj.solution import Solution

LOSS_KEYS = ("joule_J", "friction_J", "gearing_J")
"""Per-unit loss figures of the summary, in table order."""

MODE_LEGEND = "L locked, C charging, D connected"
"""What the schedule letters mean (spec section 1)."""

RESULT_STATUSES = ("optimal", "suboptimal")
"""Statuses that carry a usable result: ``suboptimal`` is the best schedule found within an
NLP budget, with its proven gap to the lower bound in ``totals["bound_gap_J"]``."""


def has_result(sol: Solution) -> bool:
    """True when the solution's figures are a result (optimal, or suboptimal with a gap)."""
    return sol.status in RESULT_STATUSES


def _unit_row(energy: dict, name: str, schedule: str) -> dict:
    return {
        "name": name,
        "schedule": schedule,
        "energy_J": float(energy["energy_J"]),
        "energy_no_regen_J": float(energy["energy_no_regen_J"]),
        "joule_J": float(energy["joule_J"]),
        "friction_J": float(energy["friction_J"]),
        "gearing_J": float(energy["gearing_J"]),
    }


def solve_summary(sol: Solution) -> dict:
    """The ``specta solve --json`` object of a solution.

    Keys: ``status``, ``solve_time_s``, ``nlp_count``, ``specta`` (``energy_J``,
    ``energy_no_regen_J``, ``joule_J``, ``friction_J``, ``gearing_J`` (units plus output
    gearbox), ``output_gearbox_J``, ``units``: one row per unit, CT units first), ``stiff``
    (``energy_J``, ``energy_no_regen_J``, ``joule_J``, ``friction_J``, ``gearing_J``,
    ``violations``: the data-sheet bounds the stiff actuator exceeds on this task, empty when
    its figures are fair). All energies in J. For a status other than ``optimal``:
    ``status``, ``reason``, ``solve_time_s``, ``nlp_count`` only.
    """
    head = {"status": sol.status, "solve_time_s": float(sol.solve_time_s)}
    if not has_result(sol):
        return {**head, "reason": sol.message or "no reason given", "nlp_count": sol.nlp_count}
    units = [_unit_row(u.energy, u.name, u.schedule) for u in sol.units]
    out_J = float(sol.output_gearbox["gearing_J"])
    specta = {
        "energy_J": float(sol.totals["energy_J"]),
        "energy_no_regen_J": float(sol.totals["energy_no_regen_J"]),
        "joule_J": math.fsum(u["joule_J"] for u in units),
        "friction_J": math.fsum(u["friction_J"] for u in units),
        "gearing_J": math.fsum(u["gearing_J"] for u in units) + out_J,
        "output_gearbox_J": out_J,
        "units": units,
    }
    stiff = _unit_row(sol.stiff, sol.stiff.get("name", "stiff"), "")
    del stiff["name"], stiff["schedule"]
    stiff["violations"] = list(sol.stiff.get("violations", []))
    out = {**head, "nlp_count": sol.nlp_count, "specta": specta, "stiff": stiff}
    if sol.status == "suboptimal":
        out["bound_gap_J"] = float(sol.totals.get("bound_gap_J", float("nan")))
        out["reason"] = sol.message
    return out


def _num(x: float | None, width: int = 10) -> str:
    return " " * (width - 1) + "-" if x is None else f"{x:{width}.3f}"


def _row(label: str, vals: tuple, extra: str = "") -> str:
    cells = "".join(_num(x) for x in vals)
    return f"{label:<22}{cells}  {extra}".rstrip()


def _gain(stiff_J: float, specta_J: float) -> str:
    gain = stiff_J - specta_J
    pct = f" ({100 * gain / stiff_J:+.1f} % of stiff)" if stiff_J > 0 else ""
    return f"{gain:.3f} J{pct}"


def format_table(sol: Solution) -> str:
    """The readable text table of ``specta solve`` (SPECTA vs stiff, energies in J).

    Rows: every unit (CT units with their schedule, one letter per lock segment), the output
    gearbox, SPECTA's total, the stiff equivalent and the gain. Columns: electrical energy
    (recuperation counted), Joule, friction and gearing losses. A non-optimal solution gives
    one line with its status and reason.
    """
    s = solve_summary(sol)
    if not has_result(sol):
        return f"SPECTA solve {s['status']}: {s['reason']}"
    task, sp, st = sol.task, s["specta"], s["stiff"]
    opts = sol.options
    lines = [
        f"SPECTA vs stiff  theta_level {task.theta_level_deg:g} deg, dtheta "
        f"{task.dtheta_deg:g} deg, MgL {task.load.MgL:g} N m",
        f"design {sol.design.name}, N1 {opts.get('N1')}, N2 {opts.get('N2')}, hysteresis "
        f"{opts.get('hysteresis')}, rising region {opts.get('rising_region')}, "
        f"method {opts.get('method')}: {sol.status} in {sol.solve_time_s:.2f} s "
        f"({sol.nlp_count} NLPs)",
        "",
        f"{'[J]':<22}{'energy':>10}{'Joule':>10}{'friction':>10}{'gearing':>10}  schedule",
    ]
    if sol.status == "suboptimal":
        lines.insert(2, f"NOT PROVEN OPTIMAL: {sol.message}")
    for u in sp["units"]:
        kind = sol.unit(u["name"]).kind
        label = f"{u['name']} ({'CT' if kind == 'ct' else kind})"
        vals = (u["energy_J"], u["joule_J"], u["friction_J"], u["gearing_J"])
        lines.append(_row(label, vals, u["schedule"]))
    lines.append(_row("output gearbox", (None, None, None, sp["output_gearbox_J"])))
    lines.append("-" * 62)
    totals = (sp["energy_J"], sp["joule_J"], sp["friction_J"], sp["gearing_J"])
    lines.append(_row("SPECTA total", totals))
    stiff_vals = (st["energy_J"], st["joule_J"], st["friction_J"], st["gearing_J"])
    lines.append(_row("stiff", stiff_vals, sol.stiff.get("name", "")))
    for violation in st["violations"]:
        lines.append(f"  stiff exceeds its data sheet: {violation}")
    lines += [
        "",
        f"gain (stiff - SPECTA)   {_gain(st['energy_J'], sp['energy_J'])}",
        f"no recuperation         SPECTA {sp['energy_no_regen_J']:.3f} J, stiff "
        f"{st['energy_no_regen_J']:.3f} J, gain "
        f"{_gain(st['energy_no_regen_J'], sp['energy_no_regen_J'])}",
    ]
    hysteresis_J = sol.totals.get("hysteresis_J", 0.0)
    if hysteresis_J:
        lines.append(f"spring hysteresis       {hysteresis_J:.3f} J dissipated in the springs")
    residual = sol.totals.get("balance_residual_J")
    if residual is not None:
        lines.append(
            f"energy balance          residual {residual:.2e} J (electrical - losses - work "
            "- stored)"
        )
    edges = ", ".join(f"{x:g}" for x in sol.segment_edges_s)
    lines.append(f"schedule                {MODE_LEGEND}; segment edges [s]: {edges}")
    return "\n".join(lines)

"""Branch and bound over the CT units' mode sequences, each candidate a fixed-schedule NLP.

With flat (constant-torque) springs the OCP separates exactly: a connected spring's torque
is fixed by the task (``T_s (1 + h sign(-w_axis))``), so the continuous unit's torque,
current and energy depend only on *which* springs are connected in each segment, and each CT
unit's own energy depends only on its own schedule (its motor and wind trajectory, an NLP
solved by IPOPT). Hence

.. math:: E(s_1, \\dots) = \\sum_j e_q(j, \\mathrm{connected}_j) + \\sum_i E_i(s_i)

with ``e_q`` evaluated in closed form per segment. The search is best-first: each unit's
schedules are grouped by their connected pattern; a group's value is bounded below by
:func:`~specta_mj.ocp.schedules.unit_schedules`' bounds until its schedules are solved
(lazily, cheapest bound first). The combination of groups with the lowest total bound is
refined until every group in it is exact; that combination is optimal (up to the NLPs'
local optimality, the gap and the smoothing allowance of
:mod:`specta_mj.ocp.schedules`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from specta_mj import physics as ph
from specta_mj.design import SpectaDesign
from specta_mj.ocp.discretization import continuous_intervals, mean
from specta_mj.ocp.options import SolveOptions
from specta_mj.ocp.schedules import ScheduleInfo

MAX_CT_UNITS = 3
"""Largest number of CT units the pattern search handles (the tensor grows as 256^n)."""


def connected_torque(spring, T_spring: float, w_axis_bar: np.ndarray, eps_rate: float):
    """Torque of a connected flat spring on the axis per interval (wind rate ``-w_axis``)."""
    if spring.hysteresis == 0.0:
        return np.full_like(w_axis_bar, T_spring)
    return T_spring * (1.0 + spring.hysteresis * ph.sign(-w_axis_bar, eps_rate))


def continuous_table(
    design: SpectaDesign, options: SolveOptions, springs, params: np.ndarray, seg: np.ndarray
) -> np.ndarray:
    """Energy of the continuous unit per segment for every connected set of CT units.

    Returns:
        (N2, 2^n_ct) array [J]; ``inf`` where a bound (current, voltage, T_max) is violated.
    """
    N, S = options.N1, options.N2
    h, w_axis, T_axis = params[0], params[1 : 1 + N], params[1 + N :]
    w_axis_bar, T_axis_bar = mean(w_axis), mean(T_axis)
    cq = design.continuous
    n_ct = len(design.ct_units)
    T_d = [
        connected_torque(springs[i], u.spring.T_spring, w_axis_bar, options.eps_rate_rad_s)
        for i, u in enumerate(design.ct_units)
    ]
    w_nodes = cq.gearbox.n * w_axis
    table = np.zeros((S, 2**n_ct))
    for mask in range(2**n_ct):
        T_q = T_axis_bar - sum(T_d[i] for i in range(n_ct) if mask >> i & 1)
        q = continuous_intervals(cq, h, w_axis, T_q, None, options.eps_power_W)
        I = q["I"]
        U = np.maximum(
            np.abs(ph.motor_voltage(cq.motor, I, w_nodes[:-1])),
            np.abs(ph.motor_voltage(cq.motor, I, w_nodes[1:])),
        )
        bad = (np.abs(I) > cq.motor.I_nom) | (U > cq.motor.U_max) | (np.abs(T_q) > cq.gearbox.T_max)
        P = q["power_W"] if options.recuperation else np.maximum(q["power_W"], 0.0)
        E = np.where(bad, np.inf, h * P)
        table[:, mask] = np.bincount(seg, weights=E, minlength=S)
        table[np.bincount(seg, weights=bad, minlength=S) > 0, mask] = np.inf
    return table


@dataclass
class _Group:
    """The schedules of one unit sharing one connected pattern."""

    items: list[ScheduleInfo]
    gap_J: float = 0.0
    next: int = 0
    best_J: float = np.inf
    best: str | None = None

    @property
    def bound(self) -> float:
        nxt = self.items[self.next].lower_bound_J if self.next < len(self.items) else np.inf
        return min(self.best_J, nxt)

    @property
    def exact(self) -> bool:
        if self.next >= len(self.items):
            return True
        return self.best_J <= self.items[self.next].lower_bound_J + self.gap_J


@dataclass
class SearchResult:
    """Outcome of the branch and bound."""

    schedules: list[str]
    energy_J: float
    unit_energy_J: list[float]
    continuous_J: float
    nlp_count: int
    iterations: int
    unit_solutions: dict = field(default_factory=dict)
    failures: list[str] = field(default_factory=list)
    gap_J: float = 0.0
    """Energy above the lowest remaining bound (0 up to the tolerance when proven optimal)."""
    proven: bool = True
    """False when the search stopped at its budget before proving optimality."""


def branch_and_bound(
    table: np.ndarray,
    spaces: list[list[ScheduleInfo]],
    solve_unit,
    gap_J: float = 0.0,
    max_iterations: int = 100_000,
    out_of_budget=None,
) -> SearchResult:
    """Best-first search for the cheapest combination of unit schedules.

    Args:
        table: :func:`continuous_table` output.
        spaces: Per CT unit, its feasible schedules (from ``unit_schedules``).
        solve_unit: ``solve_unit(i, schedule) -> (energy_J or inf, solution or None, note)``;
            solves unit ``i``'s fixed-schedule NLP.
    """
    n_ct = len(spaces)
    if n_ct > MAX_CT_UNITS:
        raise ValueError(f"branch and bound handles at most {MAX_CT_UNITS} CT units")
    groups: list[list[_Group]] = []
    masks: list[np.ndarray] = []
    for space in spaces:
        by_mask: dict[int, list[ScheduleInfo]] = {}
        for info in space:
            by_mask.setdefault(info.connected_mask, []).append(info)
        keys = sorted(by_mask)
        masks.append(np.array(keys, dtype=np.int64))
        groups.append(
            [_Group(sorted(by_mask[k], key=lambda s: s.lower_bound_J), gap_J) for k in keys]
        )

    S = table.shape[0]
    # continuous-unit energy for every combination of patterns, shape (P_1, ..., P_n)
    Eq = np.zeros([len(m) for m in masks]) if n_ct else np.zeros(())
    for j in range(S):
        idx = np.zeros([len(m) for m in masks], dtype=np.int64) if n_ct else np.zeros((), int)
        for i, m in enumerate(masks):
            shape = [1] * n_ct
            shape[i] = len(m)
            idx = idx + (((m >> j) & 1) << i).reshape(shape)
        Eq = Eq + table[j][idx]

    nlp_count, solutions, failures = 0, {}, []

    def combine(value):
        total = Eq.copy()
        for i in range(n_ct):
            shape = [1] * n_ct
            shape[i] = len(groups[i])
            total = total + np.array([value(g) for g in groups[i]]).reshape(shape)
        return total

    for it in range(max_iterations):
        total = combine(lambda g: g.bound)
        if out_of_budget is not None and out_of_budget():
            known = combine(lambda g: g.best_J)
            flat = int(np.argmin(known))
            if np.isfinite(known.flat[flat]):
                pick = np.unravel_index(flat, known.shape)
                chosen = [groups[i][pick[i]] for i in range(n_ct)]
                scheds = [g.best for g in chosen]
                return SearchResult(
                    scheds,
                    float(known.flat[flat]),
                    [g.best_J for g in chosen],
                    float(Eq[pick]),
                    nlp_count,
                    it,
                    {i: solutions.get((i, s)) for i, s in enumerate(scheds)},
                    failures,
                    gap_J=float(known.flat[flat] - np.min(total)),
                    proven=False,
                )
        flat = int(np.argmin(total))
        best = float(total.flat[flat])
        pick = np.unravel_index(flat, total.shape) if n_ct else ()
        if not np.isfinite(best):
            return SearchResult([], np.inf, [], np.inf, nlp_count, it, solutions, failures)
        chosen = [groups[i][pick[i]] for i in range(n_ct)]
        if all(g.exact for g in chosen):
            scheds = [g.best for g in chosen]
            unit_E = [g.best_J for g in chosen]
            return SearchResult(
                scheds,
                best,
                unit_E,
                float(Eq[pick]) if n_ct else float(Eq),
                nlp_count,
                it,
                {i: solutions[(i, s)] for i, s in enumerate(scheds)},
                failures,
            )
        for i, g in enumerate(chosen):
            if g.exact:
                continue
            info = g.items[g.next]
            g.next += 1
            E, sol, note = solve_unit(i, info.schedule)
            nlp_count += 1
            if note:
                failures.append(f"unit {i} {info.schedule}: {note}")
            if E < g.best_J:
                g.best_J, g.best = E, info.schedule
                solutions[(i, info.schedule)] = sol
    raise RuntimeError("branch and bound did not converge")

"""Per-unit mode sequences: which are feasible for the spring, and what they must cost at least.

A CT unit's schedule is one letter per segment (``L``, ``C``, ``D``). In a connected segment
the spring's wind follows the link, ``theta = theta_0 - n_out (q - q_0)``; locked it stays;
charging, the motor may set it anywhere in range. A schedule is feasible when some choice of
wind levels keeps the spring inside [wind_min, wind_max] throughout and returns it to
wind_min at the end (spec 3.1). This is decided exactly on the node samples, with intervals
of admissible winds propagated backwards.

The lower bound :func:`schedule_lower_bound` on a unit's electrical energy for a schedule
adds, over its charging segments:

* the holding copper loss: by Cauchy-Schwarz ``sum h R I^2 >= R (sum h I)^2 / tau``, and
  ``sum h k_t I`` is at least the spring's impulse on the motor minus what rotor inertia and
  friction can account for;
* the spring work through the gearbox: winding costs at least ``T_s (1 + h) / eta`` per rad,
  unwinding returns at most ``T_s (1 - h) eta`` per rad, and the total winding done by the
  motor is at least the minimum over feasible wind levels (a greedy nearest-point policy,
  optimal for this 1-D problem);
* the motor friction of that winding: ``sum h nu w^2 >= nu (n V)^2 / tau_C`` (Cauchy-Schwarz
  again), with ``V`` the least total wind travel and ``tau_C`` the time spent charging.

A small margin covers the efficiency smoothing (``eps_power_W``), under which the NLP's
gearbox loss is slightly below the exact law.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from specta_mj.design import CTUnitCfg
from specta_mj.ocp.discretization import SpringModel

BOUND_MARGIN_J = 0.05
"""Allowance for the efficiency smoothing in the lower bounds [J]."""


@dataclass(frozen=True)
class ScheduleInfo:
    """A feasible schedule of one unit and its bound."""

    schedule: str
    connected_mask: int
    """Bit j set when the unit is connected (D) in segment j."""
    lower_bound_J: float
    """Valid lower bound of the unit's electrical energy under this schedule."""


def segment_nodes(seg: np.ndarray, n_segments: int) -> list[np.ndarray]:
    """Node indices spanned by each segment (first node of its first interval to last)."""
    out = []
    for j in range(n_segments):
        k = np.flatnonzero(seg == j)
        out.append(np.arange(k[0], k[-1] + 2))
    return out


def _d_window(link_q: np.ndarray, n_out: float, lo: float, hi: float):
    """Admissible start winds of a connected segment and the wind shift over it."""
    rel = n_out * (link_q - link_q[0])  # wind drop relative to the start
    return lo + max(rel.max(), 0.0), hi - max(-rel.min(), 0.0), -rel[-1]


def unit_schedules(
    unit: CTUnitCfg,
    spring: SpringModel,
    link_theta: np.ndarray,
    seg: np.ndarray,
    n_segments: int,
    n_out: float,
    h: float,
    recruitable: bool = True,
) -> list[ScheduleInfo]:
    """All feasible schedules of one unit with their lower bounds (locked-only first)."""
    lo, hi = spring.wind_min_rad, spring.wind_max_rad
    nodes = segment_nodes(seg, n_segments)
    windows = [_d_window(link_theta[nd], n_out, lo, hi) for nd in nodes]
    tau = np.array([h * (len(nd) - 1) for nd in nodes])

    m, gb, sp = unit.motor, unit.gearbox, unit.spring
    T_s = sp.T_spring
    hyst = spring.hysteresis
    T_static_min = T_s * (0.0 if spring.rising_region else 1.0)
    impulse_min = (
        tau * T_static_min * (1 - hyst) * gb.eta / gb.n
        - unit.J_motor_side * m.w_max
        - m.nu * gb.n * (hi - lo)
    )
    hold_J = m.R * (np.maximum(impulse_min, 0.0) / m.k_t) ** 2 / tau
    wind_cost = T_s * (1 + hyst) / gb.eta if not spring.rising_region else 0.0
    wind_return = T_s * (1 - hyst) * gb.eta

    letters = "LCD" if recruitable else "L"
    out = []
    for sched in itertools.product(letters, repeat=n_segments):
        info = _evaluate(sched, windows, lo, hi)
        if info is None:
            continue
        up, net = info
        charging = [j for j, c in enumerate(sched) if c == "C"]
        bound = sum(hold_J[j] for j in charging)
        if charging:
            # total winding by the motor 'up', unwinding up - net; cost >= a up - b (up - net)
            bound += wind_cost * up - wind_return * (up - net)
            travel = 2 * up - net
            bound += m.nu * (gb.n * travel) ** 2 / sum(tau[j] for j in charging)
            bound -= BOUND_MARGIN_J
        mask = sum(1 << j for j, c in enumerate(sched) if c == "D")
        out.append(ScheduleInfo("".join(sched), mask, max(bound, 0.0) if "C" not in sched else bound))
    out.sort(key=lambda s: (s.schedule != "L" * n_segments, s.lower_bound_J))
    return out


def _evaluate(sched, windows, lo, hi):
    """Feasibility and minimum motor winding of a schedule, or None if infeasible.

    Returns:
        ``(up, net)``: the least total winding the motor must do over charging segments, and
        the net wind change charging segments must make (``= - sum of connected shifts``).
    """
    S = len(sched)
    # backward: admissible winds at the start of each segment, as [a, b] intervals
    feas = [None] * (S + 1)
    feas[S] = (lo, lo)
    for j in range(S - 1, -1, -1):
        a, b = feas[j + 1]
        c = sched[j]
        if c == "L":
            feas[j] = (a, b)
        elif c == "C":
            feas[j] = (lo, hi)
        else:
            w_lo, w_hi, shift = windows[j]
            a2, b2 = max(w_lo, a - shift), min(w_hi, b - shift)
            if a2 > b2 + 1e-12:
                return None
            feas[j] = (a2, b2)
    a, b = feas[0]
    if not (a - 1e-12 <= lo <= b + 1e-12):
        return None
    w, up, net = lo, 0.0, 0.0
    for j, c in enumerate(sched):
        if c == "C":
            a, b = feas[j + 1]
            target = min(max(w, a), b)
            up += max(target - w, 0.0)
            net += target - w
            w = target
        elif c == "D":
            w += windows[j][2]
    return up, net

"""Per-unit mode sequences: which are feasible for the spring, and what they must cost at least.

A CT unit's schedule is one letter per segment (``L``, ``C``, ``D``). In a connected segment
the spring's wind follows the link, ``theta = theta_0 - n_out (q - q_0)``; locked it stays;
charging, the motor may set it anywhere in range. A schedule is feasible when some choice of
wind levels keeps the spring inside [wind_min, wind_max] throughout and returns it to
wind_min at the end (spec 3.1). This is decided exactly on the node samples, with intervals
of admissible winds propagated backwards.

The lower bound :func:`schedule_lower_bound` on a unit's electrical energy for a schedule
adds, over its charging segments:

* the copper and friction loss of each charging segment: with ``D`` the wind change in it
  (the motor turns ``n D``), ``sum h k_t I >= c + nu n D`` where ``c = tau T_min / (n C_max)
  - J w_max`` is the spring's impulse on the motor less what rotor inertia can supply, so by
  Cauchy-Schwarz ``R sum h I^2 + nu sum h w^2 >= R ((c + nu n D)^+ / k_t)^2 / tau
  + nu (n D)^2 / tau``, minimised over the wind changes that segment admits (from the
  reachable and completable wind intervals at its ends);
* the spring work through the gearbox: winding costs at least ``T_s (1 + h) / eta`` per rad,
  unwinding returns at most ``T_s (1 - h) eta`` per rad, and the total winding done by the
  motor is at least the minimum over feasible wind levels (a greedy nearest-point policy,
  optimal for this 1-D problem);

The bounds are for the exact efficiency law. The NLP smooths it (``eps_power_W``): its
gearbox loss ``P (eta^-tanh(P/eps) - 1)`` falls short of the exact one by at most
``0.23 eps`` W, so a smoothed NLP may come in below a bound by up to
:func:`smoothing_allowance_J` (0.016 J per charging segment at the defaults); that, with the
search's gap, is the tolerance of the optimality claim.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from specta_mj.design import CTUnitCfg
from specta_mj.ocp.discretization import SpringModel

SMOOTHING_SHORTFALL = 0.25
"""Largest shortfall of the smoothed gearbox loss, in units of ``eps_power_W`` [W/W]."""


def smoothing_allowance_J(eps_power_W: float, charging_time_s: float) -> float:
    """How far a smoothed NLP's energy may undercut the exact-law bounds [J]."""
    return SMOOTHING_SHORTFALL * eps_power_W * charging_time_s


@dataclass(frozen=True)
class ScheduleInfo:
    """A feasible schedule of one unit and its bound."""

    schedule: str
    connected_mask: int
    """Bit j set when the unit is connected (D) in segment j."""
    lower_bound_J: float
    """Valid lower bound of the unit's electrical energy under this schedule."""
    problem_key: tuple = ()
    """Schedules with equal keys pose the same problem to the unit's own motor: the same
    charging segments and, between them, runs with the same admissible entry winds and net
    wind shift (e.g. ``D`` and ``L`` while the link stands still). Their energies are equal."""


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
    impulse_min = tau * T_static_min * (1 - hyst) * gb.eta / gb.n - unit.J_motor_side * m.w_max

    def copper_friction_J(j: int, d_lo: float, d_hi: float) -> float:
        """Least copper + friction loss of charging segment j over wind changes [d_lo, d_hi]."""
        c, t, n = impulse_min[j], tau[j], gb.n

        def q(d):
            return (m.R * (max(c + m.nu * n * d, 0.0) / m.k_t) ** 2 + m.nu * (n * d) ** 2) / t

        # convex in d: the stationary point (on the branch c + nu n d > 0), clipped
        d_star = -m.R * c / (n * (m.k_t**2 + m.R * m.nu)) if c > 0 else 0.0
        if c > 0 and c + m.nu * n * d_star < 0:
            d_star = 0.0
        return q(min(max(d_star, d_lo), d_hi))

    wind_cost = T_s * (1 + hyst) / gb.eta if not spring.rising_region else 0.0
    wind_return = T_s * (1 - hyst) * gb.eta

    letters = "LCD" if recruitable else "L"
    out = []
    for sched in itertools.product(letters, repeat=n_segments):
        info = _evaluate(sched, windows, lo, hi)
        if info is None:
            continue
        up, net, ranges = info
        bound = sum(copper_friction_J(j, *ranges[j]) for j in ranges)
        if ranges:
            # total winding by the motor 'up', unwinding up - net; cost >= a up - b (up - net)
            bound += wind_cost * up - wind_return * (up - net)
        mask = sum(1 << j for j, c in enumerate(sched) if c == "D")
        out.append(ScheduleInfo("".join(sched), mask, bound, _problem_key(sched, windows, lo, hi)))
    out.sort(key=lambda s: (s.schedule != "L" * n_segments, s.lower_bound_J))
    return out


def _problem_key(sched, windows, lo: float, hi: float) -> tuple:
    """Charging positions plus, per run between them, (entry interval, net shift)."""
    key: list = []
    a, b, shift = lo, hi, 0.0
    for j, c in enumerate(sched):
        if c == "C":
            key.append((round(a, 9), round(b, 9), round(shift, 9)))
            key.append(("C", j))
            a, b, shift = lo, hi, 0.0
        elif c == "D":
            w_lo, w_hi, s = windows[j]
            a, b = max(a, w_lo - shift), min(b, w_hi - shift)
            shift += s
    key.append((round(a, 9), round(b, 9), round(shift, 9)))
    return tuple(key)


def _evaluate(sched, windows, lo, hi):
    """Feasibility and minimum motor winding of a schedule, or None if infeasible.

    Returns:
        ``(up, net, ranges)``: the least total winding the motor must do over charging
        segments, the net wind change charging segments must make (``= - sum of connected
        shifts``), and for each charging segment ``j`` the range of wind changes it admits.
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
    # forward: winds reachable at the start of each segment (and completable)
    ranges = {}
    r_lo = r_hi = lo
    for j, c in enumerate(sched):
        r_lo, r_hi = max(r_lo, feas[j][0]), min(r_hi, feas[j][1])
        if c == "C":
            x_lo, x_hi = feas[j + 1]
            ranges[j] = (x_lo - r_hi, x_hi - r_lo)
            r_lo, r_hi = x_lo, x_hi
        elif c == "D":
            r_lo, r_hi = r_lo + windows[j][2], r_hi + windows[j][2]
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
    return up, net, ranges

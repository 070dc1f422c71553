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

import functools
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
    context: tuple = ()
    """(connected-segment windows, wind_min, wind_max) for :meth:`problem_key`."""

    def problem_key(self) -> tuple:
        """Schedules with equal keys pose the same problem to the unit's own motor: the same
        charging segments and, between them, runs with the same admissible entry winds and
        net wind shift (e.g. ``D`` and ``L`` while the link stands still). Their energies are
        equal."""
        return _problem_key(self.schedule, *self.context)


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

    wind_cost = T_s * (1 + hyst) / gb.eta if not spring.rising_region else 0.0
    wind_return = T_s * (1 - hyst) * gb.eta

    codes = _all_codes(n_segments, recruitable)
    feasible, up, net, d_lo, d_hi = _propagate(codes, windows, lo, hi)
    charging = codes == _C
    d_star = np.where(impulse_min > 0, -m.R * impulse_min / (gb.n * (m.k_t**2 + m.R * m.nu)), 0.0)
    d_star = np.where(impulse_min + m.nu * gb.n * d_star < 0, 0.0, d_star)
    d = np.clip(d_star, d_lo, d_hi)  # convex in d: the clipped stationary point is the minimum
    copper = m.R * (np.maximum(impulse_min + m.nu * gb.n * d, 0.0) / m.k_t) ** 2
    q = (copper + m.nu * (gb.n * d) ** 2) / tau
    bound = np.sum(np.where(charging, q, 0.0), axis=1)
    # total winding by the motor 'up', unwinding up - net; cost >= a up - b (up - net)
    bound += np.where(charging.any(axis=1), wind_cost * up - wind_return * (up - net), 0.0)
    masks = np.sum(np.where(codes == _D, 1 << np.arange(n_segments), 0), axis=1)
    names = _names(n_segments, recruitable)
    win = tuple(windows)
    out = [
        ScheduleInfo(names[k], int(masks[k]), float(bound[k]), (win, lo, hi))
        for k in np.flatnonzero(feasible)
    ]
    out.sort(key=lambda s: (s.schedule != "L" * n_segments, s.lower_bound_J))
    return out


_L, _C, _D = 0, 1, 2


@functools.cache
def _all_codes(n_segments: int, recruitable: bool) -> np.ndarray:
    """Every mode sequence as an (M, N2) array of 0 (L), 1 (C), 2 (D)."""
    letters = (_L, _C, _D) if recruitable else (_L,)
    return np.array(list(itertools.product(letters, repeat=n_segments)), dtype=np.int8)


@functools.cache
def _names(n_segments: int, recruitable: bool) -> tuple[str, ...]:
    return tuple("".join("LCD"[c] for c in row) for row in _all_codes(n_segments, recruitable))


def _propagate(codes: np.ndarray, windows, lo: float, hi: float):
    """Feasibility and wind bookkeeping of every schedule at once.

    Backwards, the winds at the start of each segment from which the schedule can still end
    at ``lo`` (an interval per schedule); forwards, the winds reachable there. For a charging
    segment the wind change it admits lies in ``[d_lo, d_hi]``; the greedy nearest-point
    policy gives the least total winding ``up`` and the net change ``net`` charging must make.

    Returns:
        ``(feasible, up, net, d_lo, d_hi)``; the last two are (M, N2), valid where charging.
    """
    M, S = codes.shape
    tol = 1e-12
    a = np.full((M, S + 1), lo)
    b = np.full((M, S + 1), lo)
    ok = np.ones(M, dtype=bool)
    for j in range(S - 1, -1, -1):
        c = codes[:, j]
        w_lo, w_hi, shift = windows[j]
        a_d, b_d = np.maximum(w_lo, a[:, j + 1] - shift), np.minimum(w_hi, b[:, j + 1] - shift)
        a[:, j] = np.where(c == _L, a[:, j + 1], np.where(c == _C, lo, a_d))
        b[:, j] = np.where(c == _L, b[:, j + 1], np.where(c == _C, hi, b_d))
        ok &= a[:, j] <= b[:, j] + tol
    ok &= (a[:, 0] - tol <= lo) & (lo <= b[:, 0] + tol)
    d_lo = np.zeros((M, S))
    d_hi = np.zeros((M, S))
    r_lo = np.full(M, lo)
    r_hi = np.full(M, lo)
    w = np.full(M, lo)
    up = np.zeros(M)
    net = np.zeros(M)
    for j in range(S):
        c = codes[:, j]
        shift = windows[j][2]
        r_lo, r_hi = np.maximum(r_lo, a[:, j]), np.minimum(r_hi, b[:, j])
        x_lo, x_hi = a[:, j + 1], b[:, j + 1]
        d_lo[:, j], d_hi[:, j] = x_lo - r_hi, x_hi - r_lo
        target = np.clip(w, x_lo, x_hi)
        charge = c == _C
        up += np.where(charge, np.maximum(target - w, 0.0), 0.0)
        net += np.where(charge, target - w, 0.0)
        w = np.where(charge, target, np.where(c == _D, w + shift, w))
        r_lo = np.where(charge, x_lo, np.where(c == _D, r_lo + shift, r_lo))
        r_hi = np.where(charge, x_hi, np.where(c == _D, r_hi + shift, r_hi))
    return ok, up, net, d_lo, d_hi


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

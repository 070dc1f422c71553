"""One sweep point: the SPECTA optimum, the stiff baseline on the same grid, [a rollout].

Runs in a worker process. Built solvers are cached per (design, options) and per thread,
so a worker that gets a run of points of the same design builds its NLP once
(:class:`specta_mj.ocp.OcpSolver`). Nothing here raises for a failing point: a solver
failure, bad input found late or an unexpected exception all come back as a record with
``status`` and ``message``, so the sweep goes on.

The record is flat (one row of the results table, see :mod:`specta_mj.study.store`). A CT
unit counts as *recruited* when its schedule connects its spring to the output at least
once (a ``D`` segment); a unit that is only charged and locked again does no work.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import threading
import time
import traceback
from collections import OrderedDict
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from specta_mj.exceptions import SpectaError, TaskBeyondLimitsError
from specta_mj.stiff import stiff_baseline
from specta_mj.study.plan import PointSpec
from specta_mj.study.store import is_solved

SOLVER_CACHE_SIZE = 4
"""Built solvers a worker thread keeps (one per design x options)."""

_local = threading.local()


@dataclass(frozen=True)
class PointOutcome:
    """What a worker sends back: the record and, when there is one, the solution dict."""

    key: str
    record: dict
    """Flat scalars (one row of the results table)."""
    solution: dict | None = None
    """:func:`specta_mj.solution.solution_to_dict` of the SPECTA optimum."""


def _solver(spec: PointSpec):
    """The cached OcpSolver for this point's design and options (built on first use)."""
    from specta_mj.ocp import OcpSolver, SolveOptions

    cache: OrderedDict = getattr(_local, "solvers", None) or OrderedDict()
    _local.solvers = cache
    ck = (spec.design.fingerprint(), json.dumps(spec.options, sort_keys=True, default=str))
    if ck in cache:
        cache.move_to_end(ck)
        return cache[ck]
    solver = OcpSolver(spec.design, SolveOptions(**spec.options))
    solver.stiff_design = spec.stiff  # the Solution's own stiff ledger uses the same twin
    cache[ck] = solver
    while len(cache) > SOLVER_CACHE_SIZE:
        cache.popitem(last=False)
    return solver


def base_record(spec: PointSpec) -> dict:
    """The identifying columns of a point's record."""
    return {
        "key": spec.key,
        **spec.coords,
        "design_name": spec.design.name,
        "design_fingerprint": spec.design.fingerprint(),
        "stiff_name": spec.stiff.name,
        "N1": spec.options.get("N1", 250),
        "N2": spec.options.get("N2", 8),
    }


def stiff_columns(spec: PointSpec) -> dict:
    """Energy ledger of the stiff equivalent on the point's time grid (``stiff_*``)."""
    task = spec.task
    res = stiff_baseline(spec.stiff, task.profile(task.grid(spec.options.get("N1", 250))))
    e = res.energy
    return {
        "stiff_energy_J": e.energy_J,
        "stiff_energy_no_regen_J": e.energy_no_regen_J,
        "stiff_joule_J": e.joule_J,
        "stiff_friction_J": e.friction_J,
        "stiff_gearing_J": e.gearing_J,
        "stiff_violations": "; ".join(res.violations),
    }


def solution_columns(sol: Any) -> dict:
    """SPECTA totals (``specta_*``), per-unit ledgers (``<unit>.<field>``) and recruitment."""
    out = {f"specta_{k}": v for k, v in sol.totals.items()}
    recruited = []
    for u in sol.units:
        for k in ("energy_J", "energy_no_regen_J", "joule_J", "friction_J", "gearing_J"):
            out[f"{u.name}.{k}"] = u.energy.get(k)
        if u.kind == "ct":
            out[f"{u.name}.schedule"] = u.schedule
            if "D" in u.schedule:
                recruited.append(u.name)
    out["recruited"] = ",".join(recruited)
    out["n_recruited"] = len(recruited)
    return out


def _gains(rec: dict) -> None:
    for suffix in ("energy_J", "energy_no_regen_J"):
        s, k = rec.get(f"specta_{suffix}"), rec.get(f"stiff_{suffix}")
        if s is not None and k is not None:
            rec[f"gain_{suffix}"] = k - s
    if "gain_energy_J" in rec and rec["stiff_energy_J"]:
        rec["gain_pct"] = 100.0 * rec["gain_energy_J"] / rec["stiff_energy_J"]


def _reason(exc: BaseException) -> str:
    if isinstance(exc, SpectaError):
        return f"{type(exc).__name__}: {exc}"
    tb = traceback.extract_tb(exc.__traceback__)
    where = f" at {tb[-1].filename.rsplit('/', 1)[-1]}:{tb[-1].lineno}" if tb else ""
    return f"{type(exc).__name__}: {exc}{where}"


class PointTimeoutError(Exception):
    """The point ran past its time budget (``--point-timeout``)."""


@contextmanager
def _time_budget(seconds: float | None):
    """Raise PointTimeoutError in this thread after ``seconds`` (main thread only: SIGALRM).

    The OCP is a sequence of NLP solves called from Python, so the timeout lands at the
    next return to Python, i.e. at most one NLP late.
    """
    if not seconds or threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_alarm(signum, frame):
        raise PointTimeoutError(f"no result within {seconds:g} s (--point-timeout)")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def run_point(spec: PointSpec) -> PointOutcome:
    """Solve SPECTA and the stiff equivalent at one point (never raises for the point)."""
    t0 = time.perf_counter()
    rec = base_record(spec)
    solution = None
    try:
        rec.update(stiff_columns(spec))
        solver = _solver(spec)  # building it is not charged to the point's budget
        with _time_budget(spec.timeout_s):
            sol = solver.solve(spec.task)
        rec["status"], rec["message"] = sol.status, sol.message
        rec["solve_time_s"], rec["nlp_count"] = sol.solve_time_s, sol.nlp_count
        if is_solved(sol.status):
            rec.update(solution_columns(sol))
            from specta_mj.solution import solution_to_dict

            solution = solution_to_dict(sol)
            if spec.rollout:
                from specta_mj.study.rollout import rollout_columns

                rec.update(rollout_columns(sol))
    except TaskBeyondLimitsError as e:
        rec["status"], rec["message"] = "beyond_limits", str(e)
    except PointTimeoutError as e:
        rec["status"], rec["message"] = "timeout", str(e)
        _local.solvers = None  # interrupted mid-solve: do not reuse that solver
    except Exception as e:  # a point must never stop the sweep; the reason is stored
        rec["status"], rec["message"] = "error", _reason(e)
    _gains(rec)
    rec["point_time_s"] = time.perf_counter() - t0
    rec["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return PointOutcome(key=spec.key, record=rec, solution=solution)

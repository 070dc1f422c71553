"""The OCP as a mixed-integer NLP for casadi's bonmin: an independent check of the search.

The mode weights of every CT unit and segment become binaries (cC + cD <= 1 is already a
constraint); everything else is the joint NLP of :class:`~specta_mj.ocp.nlp.ScheduleNLP`.
Bonmin's B-BB treats the (mildly non-convex) relaxations as convex, so it is a heuristic
cross-check, slow at the full problem size: the tests run it on a coarse grid.
"""

from __future__ import annotations

import contextlib
import os
import sys

import casadi as ca
import numpy as np

from specta_mj.ocp.discretization import MODES
from specta_mj.ocp.nlp import ScheduleNLP


def solve_minlp(
    nlp: ScheduleNLP,
    params: np.ndarray,
    recruitable: list[bool] | None = None,
    time_limit_s: float = 600.0,
) -> tuple[list[str] | None, int, str]:
    """Solve the MINLP with bonmin.

    Returns:
        ``(schedules, node_count, note)``; ``schedules`` is None when bonmin found no
        integer solution (``note`` says why).
    """
    L = nlp.layout
    discrete = np.zeros(L.size, dtype=bool)
    for i in nlp.ct:
        for k in ("cC", "cD"):
            discrete[L.offsets[f"{k}{i}"]] = True
    solver = ca.nlpsol(
        "specta_minlp",
        "bonmin",
        nlp.nlp,
        {
            "discrete": discrete.tolist(),
            "print_time": False,
            "bonmin.algorithm": "B-BB",
            "bonmin.time_limit": time_limit_s,
            "bonmin.print_level": 0,
            "bonmin.bb_log_level": 0,
            "bonmin.nlp_log_level": 0,
            "bonmin.allowable_gap": 1e-4,
            "bonmin.integer_tolerance": 1e-6,
            "bonmin.node_limit": 200_000,
            "bonmin.tree_search_strategy": "dive",
        },
    )
    lbx, ubx = nlp.lbx0.copy(), nlp.ubx0.copy()
    for i in nlp.ct:
        if recruitable is not None and not recruitable[i]:
            for k in ("cC", "cD"):
                ubx[L.offsets[f"{k}{i}"]] = 0.0
    x0 = np.clip(nlp.initial_guess(params), lbx, ubx)
    with _quiet_stdout():  # bonmin's node log ignores its print levels
        sol = solver(x0=x0, p=params, lbx=lbx, ubx=ubx, lbg=nlp.lbg, ubg=nlp.ubg)
    stats = solver.stats()
    status = str(stats.get("return_status", "unknown"))
    nodes = int(stats.get("iter_count", 0) or 0)
    if not stats.get("success", False):
        return None, nodes, f"bonmin: {status}"
    x = np.asarray(sol["x"]).ravel()
    schedules = []
    for i in range(len(nlp.design.ct_units)):
        if i not in nlp.ct:
            schedules.append("L" * nlp.layout.S)
            continue
        cC = np.round(x[L.offsets[f"cC{i}"]]).astype(int)
        cD = np.round(x[L.offsets[f"cD{i}"]]).astype(int)
        schedules.append("".join(MODES[c + 2 * d] for c, d in zip(cC, cD, strict=True)))
    return schedules, nodes, status


@contextlib.contextmanager
def _quiet_stdout():
    """Send the C-level stdout to /dev/null for the duration (keeps --json output clean)."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)

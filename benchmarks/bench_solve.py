"""Time `solve` at the two reference working points, cold and warm; print seconds and NLPs.

Cold: a new OcpSolver (builds the casadi NLPs) and a first solve. Warm: the same solver on
the next task (what sweeps do). Target (issue 2): <= 1 s per working point once built.

    python benchmarks/bench_solve.py [--hysteresis 0.1] [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import time

from specta_mj import catalog
from specta_mj.ocp import OcpSolver, SolveOptions
from specta_mj.task import TaskCfg

POINTS = [(70.0, 10.0), (120.0, 20.0)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hysteresis", type=float, default=0.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    opts = SolveOptions(hysteresis=args.hysteresis)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}")
    print(f"options: N1 {opts.N1}, N2 {opts.N2}, hysteresis {opts.hysteresis}")
    print(f"{'point':>12} {'phase':>6} {'build_s':>8} {'solve_s':>8} {'cpu_s':>7} {'NLPs':>5} "
          f"{'energy_J':>9} schedules")  # fmt: skip
    for th, dth in POINTS:
        task = TaskCfg(theta_level_deg=th, dtheta_deg=dth)
        t0 = time.perf_counter()
        solver = OcpSolver(catalog.REFERENCE_SPECTA, opts)
        build = time.perf_counter() - t0
        for phase in ["cold"] + ["warm"] * args.repeat:
            c0, t0 = time.process_time(), time.perf_counter()
            sol = solver.solve(task)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            scheds = " ".join(u.schedule for u in sol.units if u.schedule)
            print(f"{th:5.0f},{dth:4.0f}   {phase:>6} {build if phase == 'cold' else 0:8.3f} "
                  f"{wall:8.3f} {cpu:7.3f} {sol.nlp_count:5d} "
                  f"{sol.totals.get('energy_J', float('nan')):9.3f} {scheds}")  # fmt: skip


if __name__ == "__main__":
    main()

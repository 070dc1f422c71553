"""Benchmark: the 50 s rollout at 1 ms with full bookkeeping (spec target: >= 100x real time).

Solves the reference working point (70 deg, 10 deg, MgL 15) with the OCP, then rolls it out
``--repeat`` times and prints steps/s and the real-time factor of the stepping loop (wall
time, as ``specta rollout`` reports it, and the process's CPU time, which other jobs on the
machine do not inflate) and of the whole call (plan + loop + ledger + log). For scale it
also times a bare ``mj_step`` loop on the same model. The load average is printed last.

    python benchmarks/bench_rollout.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import mujoco

from specta_mj import catalog
from specta_mj.cosim import rollout
from specta_mj.mjcf import build_model
from specta_mj.task import TaskCfg


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    from specta_mj.ocp import SolveOptions, solve

    sol = solve(
        catalog.REFERENCE_SPECTA, TaskCfg(theta_level_deg=70, dtheta_deg=10), SolveOptions()
    )
    print(f"solution: {sol.status}, schedules {[u.schedule for u in sol.units if u.schedule]}")
    loop, total, cpu = [], [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        res = rollout(sol)
        total.append(time.perf_counter() - t0)
        loop.append(res.summary["wall_s"])
        cpu.append(res.summary["cpu_s"])
    steps = res.summary["steps"]
    sim = res.summary["sim_s"]
    m = build_model(catalog.REFERENCE_SPECTA)
    d = mujoco.MjData(m)
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    bare, bare_cpu = time.perf_counter() - t0, time.process_time() - c0
    best, med = min(loop), statistics.median(loop)
    print(
        f"steps per rollout: {steps} ({sim:.0f} s at {res.summary['sim_s'] / steps * 1e3:.0f} ms)"
    )
    print(f"loop  best {best:.3f} s: {steps / best:,.0f} steps/s, {sim / best:.0f}x real time")
    print(f"loop  median {med:.3f} s: {steps / med:,.0f} steps/s, {sim / med:.0f}x real time")
    print(f"loop  CPU time best {min(cpu):.3f} s: {steps / min(cpu):,.0f} steps/s, "
          f"{sim / min(cpu):.0f}x real time (other jobs on the machine removed)")  # fmt: skip
    print(f"whole rollout() best {min(total):.3f} s: {sim / min(total):.0f}x real time "
          "(plan + loop + ledger + log)")  # fmt: skip
    print(
        f"bare mj_step loop {bare:.3f} s wall, {bare_cpu:.3f} s CPU: {steps / bare_cpu:,.0f} "
        f"steps/s CPU (Python bookkeeping costs {(min(cpu) - bare_cpu) / steps * 1e6:.1f} "
        "us/step CPU)"
    )
    print(
        f"energy {res.summary['energy_J']:.3f} J vs OCP {res.summary['ocp_energy_J']:.3f} J, "
        f"ledger residual {res.summary['ledger_residual_rel']:.1e}"
    )
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()

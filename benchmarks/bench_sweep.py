"""Benchmark: the study's full grid (18 x 7 at MgL 15), ideal and 10 % hysteresis springs.

Runs ``specta sweep --theta-level 0:170:10 --dtheta 0:30:5 --mgl 15 --hysteresis 0,0.1`` in a
fresh folder (252 points) on a local pool and prints the wall time, the time per point and
the slowest points. The issue's target is <= 3 min for the 252 points on 2 cores.

    python benchmarks/bench_sweep.py [--workers 2] [--n1 250] [--out DIR] [--keep]
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from specta_mj.study.grid import parse_values
from specta_mj.study.plan import SweepCfg, expand
from specta_mj.study.runner import run_sweep
from specta_mj.study.store import StudyStore, load_results, write_table


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=None, help="local processes (default: cores)")
    ap.add_argument("--n1", type=int, default=250)
    ap.add_argument("--theta-level", default="0:170:10")
    ap.add_argument("--dtheta", default="0:30:5")
    ap.add_argument("--hysteresis", default="0,0.1")
    ap.add_argument("--max-nlps", type=int, default=None, help="NLP budget per point")
    ap.add_argument("--out", default=None, help="study folder (default: a temporary one)")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = ap.parse_args()

    cfg = SweepCfg(
        theta_level_deg=parse_values("--theta-level", args.theta_level),
        dtheta_deg=parse_values("--dtheta", args.dtheta),
        MgL=(15,),
        hysteresis=tuple(float(h) for h in parse_values("--hysteresis", args.hysteresis)),
        options={
            "N1": args.n1,
            "N2": 8,
            "method": "bnb",
            "rising_region": False,
            "recuperation": True,
            **({"max_nlps": args.max_nlps} if args.max_nlps is not None else {}),
        },
    )
    root = Path(args.out or tempfile.mkdtemp(prefix="bench_sweep_"))
    if (root / "study.json").exists():
        raise SystemExit(f"{root} already holds a study; the benchmark needs a fresh folder")
    points = expand(cfg)
    store = StudyStore(root)
    store.begin_run(cfg, points, ["bench_sweep.py"])
    t0 = time.perf_counter()
    summary = run_sweep(points, store, workers=args.workers, progress=True)
    wall = time.perf_counter() - t0
    write_table(root)
    df = load_results(root)
    pt = df["point_time_s"].astype(float)
    print(summary.line())
    counts = ", ".join(f"{s} {n}" for s, n in df.status.value_counts().items())
    print(f"points            {len(df)}  ({counts})")
    print(f"wall time         {wall:.1f} s   target <= 180 s")
    print(f"wall per point    {wall / max(len(df), 1):.3f} s")
    print(
        f"cpu per point     median {pt.median():.2f} s, p90 {pt.quantile(0.9):.2f} s, "
        f"max {pt.max():.2f} s, sum {pt.sum():.1f} s"
    )
    slow = df.sort_values("point_time_s", ascending=False).head(8)
    print("slowest points    (theta_level, dtheta, hysteresis: seconds, NLPs)")
    for _, r in slow.iterrows():
        print(
            f"  {r.theta_level_deg:>5} {r.dtheta_deg:>4} {r.hysteresis:>4}: "
            f"{r.point_time_s:6.1f} s  {r.get('nlp_count', float('nan')):>5}"
        )
    if args.out is None and not args.keep:
        shutil.rmtree(root)
    else:
        print(f"study kept in {root}")


if __name__ == "__main__":
    main()

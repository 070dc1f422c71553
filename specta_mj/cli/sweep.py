"""``specta sweep``: solve SPECTA and the stiff equivalent over a grid, resumably."""

from __future__ import annotations

import argparse
import sys

from specta_mj.study.grid import parse_set, parse_values


def register(subparsers) -> None:
    """Add the ``sweep`` subcommand."""
    p = subparsers.add_parser(
        "sweep",
        help="solve SPECTA + stiff over a grid of task and design parameters (resumable)",
        description="Every point solves SPECTA and the stiff equivalent and is stored at once; "
        "run the same command again to resume. Value lists: START:STOP:STEP (inclusive) or a "
        "comma list.",
    )
    p.add_argument("--theta-level", default="70", help="mean angles [deg], e.g. 0:170:10")
    p.add_argument("--dtheta", default="10", help="oscillation amplitudes [deg], e.g. 0:30:5")
    p.add_argument("--mgl", default="15", help="gravity torque MgL [N m], e.g. 10,15,20")
    p.add_argument("--hysteresis", default="0", help="spring hysteresis fractions, e.g. 0,0.1")
    p.add_argument("--design", default="specta-reference", help="SPECTA design FILE[,FILE...]")
    p.add_argument("--stiff", default="stiff-reference", help="stiff design file or name")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="PATH=VALUES",
        help="vary a design parameter, e.g. unit2.gearbox.eta=0.59:0.9:0.05 (repeatable)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="study folder")
    p.add_argument("--workers", type=int, default=None, help="local processes (default: cores)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS", help="Dask scheduler address")
    p.add_argument("--rollout", action="store_true", help="also check each schedule in MuJoCo")
    p.add_argument("--n1", type=int, default=250, help="time points over the task (N1)")
    p.add_argument("--n2", type=int, default=8, help="lock-state segments (N2)")
    p.add_argument("--method", default="bnb", help="OCP method: bnb or bonmin")
    p.add_argument(
        "--max-nlps",
        type=int,
        default=None,
        metavar="N",
        help="NLP budget of the schedule search per point (status suboptimal when reached)",
    )
    p.add_argument(
        "--rising-region", action="store_true", help="springs may use their rising region"
    )
    p.add_argument("--no-recuperation", action="store_true", help="clamp negative power at zero")
    p.add_argument(
        "--point-timeout",
        type=float,
        default=None,
        metavar="S",
        help="give up a point's SPECTA solve after S seconds (stored as status timeout)",
    )
    p.add_argument("--retry-failed", action="store_true", help="recompute stored failed points")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def config_from_args(args: argparse.Namespace):
    """The :class:`~specta_mj.study.plan.SweepCfg` of parsed arguments (raises ConfigError)."""
    from specta_mj.study.plan import SweepCfg

    return SweepCfg(
        theta_level_deg=parse_values("--theta-level", args.theta_level),
        dtheta_deg=parse_values("--dtheta", args.dtheta),
        MgL=parse_values("--mgl", args.mgl),
        hysteresis=tuple(float(h) for h in parse_values("--hysteresis", args.hysteresis)),
        designs=parse_values("--design", args.design, numeric=False),
        overrides=tuple(parse_set(s) for s in args.set),
        stiff=args.stiff,
        options={
            "N1": args.n1,
            "N2": args.n2,
            "method": args.method,
            "rising_region": args.rising_region,
            "recuperation": not args.no_recuperation,
            **({"max_nlps": args.max_nlps} if args.max_nlps is not None else {}),
        },
        rollout=args.rollout,
        timeout_s=args.point_timeout,
    )


def run(args: argparse.Namespace) -> int:
    """Expand the grid, skip stored points, compute the rest, print the summary."""
    from specta_mj.study.plan import expand
    from specta_mj.study.runner import run_sweep
    from specta_mj.study.store import StudyStore, write_table

    cfg = config_from_args(args)
    points = expand(cfg)
    store = StudyStore(args.out)
    store.begin_run(cfg, points, ["specta", *sys.argv[1:]])
    summary = run_sweep(
        points,
        store,
        workers=args.workers,
        scheduler=args.scheduler,
        retry_failed=args.retry_failed,
        progress=not args.no_progress,
    )
    write_table(args.out)
    print(summary.line())
    print(f"results: {args.out}/results.csv (load with specta_mj.study.load_results)")
    return 0

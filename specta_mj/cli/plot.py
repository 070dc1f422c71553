"""``specta plot DIR``: the study's maps, loss bars, sensitivity curves (PNG + PDF)."""

from __future__ import annotations

import argparse

from specta_mj.exceptions import ConfigError


def parse_points(items: list[str]) -> tuple[tuple[float, float], ...]:
    """``--at 70,10`` items as (theta_level, dtheta) pairs [deg] (raises ConfigError)."""
    from specta_mj.study.slices import WORKING_POINTS

    if not items:
        return WORKING_POINTS
    out = []
    for s in items:
        parts = s.split(",")
        try:
            th, dth = (float(p) for p in parts)
        except ValueError:
            raise ConfigError("--at", s, "THETA_LEVEL,DTHETA in deg, e.g. 70,10") from None
        out.append((th, dth))
    return tuple(out)


def add_common(p) -> None:
    """Arguments shared by ``plot`` and ``report``."""
    p.add_argument("dir", metavar="DIR", help="study folder written by specta sweep")
    p.add_argument(
        "--at",
        action="append",
        default=[],
        metavar="THETA,DTHETA",
        help="working point for loss bars and histories [deg] (repeatable; default 70,10 "
        "and 120,20; the nearest grid point is used)",
    )


def register(subparsers) -> None:
    """Add the ``plot`` subcommand."""
    p = subparsers.add_parser("plot", help="write a study's figures (PNG and PDF)")
    add_common(p)
    p.add_argument("--out", default=None, help="figure folder (default DIR/figures)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write every figure and list them."""
    from specta_mj.study.figures import write_figures

    paths = write_figures(args.dir, args.out, parse_points(args.at))
    if not paths:
        print(f"plot: {args.dir} has no stored points yet")
        return 0
    pngs = [p for p in paths if p.suffix == ".png"]
    print(f"plot: {len(pngs)} figures (PNG + PDF) in {pngs[0].parent}")
    for p in pngs:
        print(f"  {p.name}")
    return 0

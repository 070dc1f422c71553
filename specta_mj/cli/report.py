"""``specta report DIR``: a Markdown summary of a study (writes the figures too)."""

from __future__ import annotations

import argparse

from specta_mj.cli.plot import add_common, parse_points


def register(subparsers) -> None:
    """Add the ``report`` subcommand."""
    p = subparsers.add_parser("report", help="write DIR/report.md (maps, tables, recruitment)")
    add_common(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the figures and ``DIR/report.md``."""
    from specta_mj.study.report import write_report

    path = write_report(args.dir, parse_points(args.at))
    print(f"report: {path}")
    return 0

"""The ``specta`` command line: one module per subcommand, each with ``register(subparsers)``.

Errors meant for people (:class:`~specta_mj.exceptions.SpectaError`, including every
ConfigError) print as one line ``specta: error: ...`` and exit with code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from specta_mj.exceptions import SpectaError

SUBCOMMANDS = ("solve", "rollout", "view", "sweep", "plot", "report")
"""Modules of ``specta_mj.cli`` that add a subcommand (missing ones are skipped)."""


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a usage error on one line, exit code 2."""

    def error(self, message: str):  # noqa: D102
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every available subcommand."""
    parser = OneLineParser(
        prog="specta",
        description="SPECTA actuator: energy-optimal control, MuJoCo rollouts, viewer, studies.",
    )
    sub = parser.add_subparsers(dest="command", parser_class=OneLineParser)
    for name in SUBCOMMANDS:
        try:
            module = importlib.import_module(f"specta_mj.cli.{name}")
        except ModuleNotFoundError as e:
            if e.name == f"specta_mj.cli.{name}":
                continue
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``specta`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return int(args.func(args) or 0)
    except SpectaError as e:
        sys.stderr.write(f"specta: error: {e}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("specta: interrupted\n")
        return 130


if __name__ == "__main__":
    raise SystemExit(main())

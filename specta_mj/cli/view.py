"""``specta view``: the browser 3D viewer (viser) for a rollout, a solution, or live driving.

``specta view LOG.npz`` plays a rollout log; ``specta view SOLUTION.json`` rolls the solution
out with the co-simulation first; ``specta view --live [--design D]`` runs the
co-simulation inside the viewer with GUI controls. The file kind is read from its content.
The server's URL is printed; a port in use is replaced by the next free one (printed too).
Ctrl+C or SIGTERM stops the server (exit 0). Bad input -- a missing or corrupt file,
another format or version, an invalid port or host -- is one line ``specta: error: ...``
and exit code 2.
"""

from __future__ import annotations

import argparse
import signal
import sys

from specta_mj.exceptions import ConfigError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``view`` subcommand."""
    p = subparsers.add_parser(
        "view",
        help="browser 3D viewer: play a rollout or solution, or drive the mechanism live",
        description=(
            "Start a viser server showing the SPECTA mechanism in the browser: play a rollout "
            "log or a solution (rolled out first) with lock states, spring wind and charts, "
            "or run the co-simulation live with GUI controls (--live)."
        ),
    )
    p.add_argument(
        "source",
        nargs="?",
        metavar="SOLUTION_OR_LOG",
        help="solution JSON (specta solve --out) or rollout log NPZ (specta rollout --out)",
    )
    p.add_argument("--port", type=int, default=8080, help="port to serve on (default 8080)")
    p.add_argument(
        "--host", default="0.0.0.0", help="address to bind (default 0.0.0.0: all interfaces)"
    )
    p.add_argument("--live", action="store_true", help="run the co-simulation in the viewer")
    p.add_argument(
        "--design",
        default=None,
        metavar="NAME_OR_TOML",
        help="live mode: SPECTA design, catalog name or TOML file (default specta-reference)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load, serve, print the URL, loop until Ctrl+C."""
    from specta_mj.viewer.gui import check_host, check_port, server_url, start_server

    check_port(args.port)
    check_host(args.host)
    if args.live and args.source is not None:
        raise ConfigError("SOLUTION_OR_LOG", args.source, "no file with --live")
    if args.source is None and not args.live:
        raise ConfigError("SOLUTION_OR_LOG", None, "a solution JSON or rollout log, or --live")
    if args.design is not None and not args.live:
        raise ConfigError("--design", args.design, "only with --live")
    if args.live:
        from specta_mj.viewer.live import prepare_live

        start = prepare_live(args.design)
    else:
        from specta_mj.viewer.playback import prepare_playback

        start = prepare_playback(args.source)
    server = start_server(args.port, args.host)
    loop = start(server)
    print(f"specta view: {server_url(server)}  (Ctrl+C to stop)", flush=True)
    # SIGTERM (a service manager, `kill`) stops as cleanly as Ctrl+C.
    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        loop.run()
    except KeyboardInterrupt:
        sys.stderr.write("specta view: stopped\n")
    finally:
        signal.signal(signal.SIGTERM, previous)
        loop.stop()
        server.stop()
    return 0


def _raise_interrupt(signum, frame) -> None:
    raise KeyboardInterrupt

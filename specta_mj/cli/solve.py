"""``specta solve``: energy-optimal SPECTA control for one working point, against the stiff twin.

Prints the text table of :mod:`specta_mj.table` (or, with ``--json``, exactly one JSON object
on stdout), and optionally writes the solution file (``--out``, atomically) and PNG figures
(``--plot``). Exit codes: 0 a result (``optimal``, or ``suboptimal`` when ``--max-nlps`` ran
out, with the proven gap), 1 ``infeasible`` or ``failed`` (status and reason, no figures that
look like a result), 2 bad input (one line naming the field, the value and what is allowed).

Solver chatter (IPOPT, bonmin) never reaches stdout: it is discarded, or sent to stderr with
``--verbose``; progress and warnings on ``sys.stderr`` always reach stderr. An exception
escaping the solver (other than a SpectaError, which is bad input) is reported as status
``failed`` with its one-line reason (traceback on stderr with ``--verbose``). A failed solve
writes neither ``--out`` nor ``--plot``, so an existing solution file is kept as it was (our
choice: a failed result must not replace a good one).
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import json
import math
import os
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path

from specta_mj import catalog
from specta_mj.design import SpectaDesign, StiffDesign
from specta_mj.design_io import load_design, with_override
from specta_mj.exceptions import ConfigError, SpectaError, UnknownNameError
from specta_mj.parts import LoadCfg
from specta_mj.solution import Solution, save_solution
from specta_mj.table import format_table, has_result, solve_summary
from specta_mj.task import TaskCfg


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``solve`` subcommand."""
    p = subparsers.add_parser(
        "solve",
        help="energy-optimal SPECTA control of one working point vs the stiff actuator",
        description=(
            "Minimise SPECTA's electrical energy over the pendulum task (motor currents and the "
            "lock-state schedule) and compare it with the stiff equivalent."
        ),
    )
    task = p.add_argument_group("task")
    task.add_argument(
        "--theta-level",
        type=float,
        default=70.0,
        metavar="DEG",
        help="mean angle of the oscillation [deg] (default 70)",
    )
    task.add_argument(
        "--dtheta",
        type=float,
        default=10.0,
        metavar="DEG",
        help="oscillation amplitude [deg] (default 10)",
    )
    task.add_argument(
        "--mgl",
        type=float,
        default=15.0,
        metavar="NM",
        help="gravity torque MgL [N m] (default 15)",
    )
    des = p.add_argument_group("designs")
    des.add_argument(
        "--design",
        metavar="FILE",
        help="SPECTA design: TOML file or catalog name (default specta-reference)",
    )
    des.add_argument(
        "--stiff-design",
        metavar="FILE",
        help="stiff design: TOML file or catalog name (default stiff-reference)",
    )
    des.add_argument(
        "--eta-out",
        type=float,
        metavar="ETA",
        help="override the output gearbox efficiency, in (0, 1]",
    )
    ocp = p.add_argument_group("optimal control")
    ocp.add_argument(
        "--hysteresis",
        type=float,
        default=0.0,
        metavar="FRACTION",
        help="spring hysteresis as a fraction of T_spring (default 0; 0.1 = 10 %%)",
    )
    ocp.add_argument(
        "--units",
        metavar="LIST",
        help="comma-separated CT units that may be recruited, e.g. unit1; "
        "'none' for none (default all)",
    )
    ocp.add_argument(
        "--rising-region",
        action="store_true",
        help="let the springs use their rising region (default flat region only)",
    )
    ocp.add_argument(
        "--no-recuperation",
        action="store_true",
        help="clamp negative electrical power at zero in the objective",
    )
    ocp.add_argument(
        "--n1", type=int, default=250, metavar="N", help="time points over the task (default 250)"
    )
    ocp.add_argument(
        "--n2", type=int, default=8, metavar="N", help="lock-state segments (default 8)"
    )
    ocp.add_argument(
        "--method",
        choices=("bnb", "bonmin"),
        default="bnb",
        help="schedule search: branch and bound over IPOPT NLPs, or bonmin MINLP",
    )
    ocp.add_argument(
        "--max-nlps",
        type=int,
        metavar="N",
        help="NLP budget of the schedule search; when it runs out the best schedule found is "
        "reported as suboptimal with its gap (default no budget)",
    )
    out = p.add_argument_group("output")
    out.add_argument("--out", metavar="FILE", help="write the solution file (JSON) here")
    out.add_argument("--plot", metavar="DIR", help="write PNG figures into this folder")
    out.add_argument(
        "--json",
        action="store_true",
        help="print exactly one JSON object on stdout instead of the table",
    )
    out.add_argument(
        "--verbose", action="store_true", help="show the solver's own output (on stderr)"
    )
    p.set_defaults(func=run)


def parse_units(text: str | None, design: SpectaDesign) -> tuple[str, ...] | None:
    """CT unit names from ``--units`` (``None``: all may be recruited; ``"none"``: none).

    Raises:
        UnknownNameError: a name that is not one of the design's CT units.
    """
    if text is None:
        return None
    if text.strip().lower() == "none":
        return ()
    names = tuple(x.strip() for x in text.split(",") if x.strip())
    known = [u.name for u in design.ct_units]
    for name in names:
        if name not in known:
            raise UnknownNameError("--units", name, known + ["none"])
    if not names:
        raise ConfigError("--units", text, "comma-separated CT unit names, or none")
    return tuple(dict.fromkeys(names))


def _load(path: str | None, default, kind: type, what: str):
    if path is None:
        return default
    design = load_design(path)
    if not isinstance(design, kind):
        other = "stiff" if isinstance(design, StiffDesign) else "specta"
        want = "specta" if kind is SpectaDesign else "stiff"
        raise ConfigError(what, path, f'a design of kind "{want}" (this one is "{other}")')
    return design


def _with_eta_out(design: SpectaDesign, eta: float) -> SpectaDesign:
    try:
        return with_override(design, "output_gearbox.eta", eta)
    except ConfigError as e:
        raise ConfigError("--eta-out", eta, e.allowed) from None


def _check_paths(args: argparse.Namespace) -> None:
    """Refuse unusable output paths before spending time on the solve."""
    if args.out is not None and Path(args.out).is_dir():
        raise ConfigError("--out", args.out, "a file path (this is a folder)")
    if args.plot is not None and Path(args.plot).exists() and not Path(args.plot).is_dir():
        raise ConfigError("--plot", args.plot, "a folder (this is a file)")


@contextlib.contextmanager
def solver_output(verbose: bool) -> Iterator[None]:
    """Keep stdout clean (and stderr quiet unless ``verbose``) while the solver runs.

    CasADi routes IPOPT's and bonmin's output through Python's ``sys.stdout``; C++ libraries
    may also write to file descriptors 1 and 2 directly. For the duration, ``sys.stdout``
    and fd 1 go to stderr (``verbose``) or ``/dev/null``, and fd 2 to ``/dev/null`` unless
    ``verbose``. ``sys.stderr`` (progress, warnings) still reaches the real stderr.
    """
    libc = ctypes.CDLL(None)
    for stream in (sys.stdout, sys.stderr):
        stream.flush()
    libc.fflush(None)
    try:
        saved = {1: os.dup(1), 2: os.dup(2)}
    except OSError:  # no standard descriptors at all: nothing to protect
        yield
        return
    py_out, py_err = sys.stdout, sys.stderr
    real_err = os.fdopen(os.dup(saved[2]), "w", buffering=1)
    null_out = open(os.devnull, "w")  # closed in finally
    sink = os.dup(saved[2]) if verbose else os.open(os.devnull, os.O_WRONLY)
    os.dup2(sink, 1)
    if not verbose:
        os.dup2(sink, 2)
    os.close(sink)
    if _on_fd(py_err, 2):
        sys.stderr = real_err
    sys.stdout = sys.stderr if verbose else null_out
    try:
        yield
    finally:
        libc.fflush(None)
        real_err.flush()
        for fd, dup in saved.items():
            os.dup2(dup, fd)
            os.close(dup)
        sys.stdout, sys.stderr = py_out, py_err
        real_err.close()
        null_out.close()


def _on_fd(stream, fd: int) -> bool:
    try:
        return stream.fileno() == fd
    except (AttributeError, OSError, ValueError):
        return False


def _finite_or_failed(sol: Solution) -> Solution:
    """Downgrade an 'optimal' solution whose figures are not finite to 'failed'."""
    if not has_result(sol):
        return sol
    s = solve_summary(sol)
    figures = [v for v in s["specta"].values() if isinstance(v, float)]
    figures += [v for u in s["specta"]["units"] for v in u.values() if isinstance(v, float)]
    figures += [v for v in s["stiff"].values() if isinstance(v, float)]
    if all(math.isfinite(x) for x in figures):
        return sol
    sol.status = "failed"
    sol.message = f"solver returned non-finite energies (was: {sol.message})"
    return sol


def _solve(design, stiff, task, options, verbose: bool) -> Solution:
    """Run the OCP with stdout protected; a crash is returned as status ``failed``."""
    from specta_mj.ocp import solve

    try:
        with solver_output(verbose):
            sol = solve(design, task, options, stiff_design=stiff)
    except SpectaError:
        raise
    except Exception as e:  # a crash inside the solver is a failed solve, not a traceback
        if verbose:
            traceback.print_exc()
        sol = Solution(
            status="failed",
            message=f"solver crashed: {type(e).__name__}: {e}".splitlines()[0],
            design=design,
            task=task,
            options=options.as_dict(),
        )
    return _finite_or_failed(sol)


def _write_outputs(sol: Solution, args: argparse.Namespace) -> None:
    """``--out`` (atomic) and ``--plot``, before anything is printed as a result."""
    if args.out is not None:
        try:
            save_solution(sol, args.out)
        except OSError as e:
            raise ConfigError("--out", args.out, f"a writable file path ({e.strerror})") from None
        sys.stderr.write(f"specta: wrote {args.out}\n")
    if args.plot is not None:
        from specta_mj.solution_plots import write_solution_plots

        try:
            paths = write_solution_plots(sol, args.plot)
        except OSError as e:
            raise ConfigError("--plot", args.plot, f"a writable folder ({e.strerror})") from None
        sys.stderr.write(f"specta: wrote {len(paths)} figures to {args.plot}\n")


def run(args: argparse.Namespace) -> int:
    """Execute ``specta solve``; returns the exit code (0 a result, 1 infeasible/failed)."""
    from specta_mj.ocp import SolveOptions

    design = _load(args.design, catalog.REFERENCE_SPECTA, SpectaDesign, "--design")
    if args.eta_out is not None:
        # Applied to the design rather than as SolveOptions.eta_out, so the solution file's
        # design carries the efficiency it was solved for (rollout and viewer read it there).
        design = _with_eta_out(design, args.eta_out)
    stiff = _load(args.stiff_design, catalog.STIFF_REFERENCE, StiffDesign, "--stiff-design")
    task = TaskCfg(
        theta_level_deg=args.theta_level,
        dtheta_deg=args.dtheta,
        load=LoadCfg(MgL=args.mgl),
    )
    options = SolveOptions(
        N1=args.n1,
        N2=args.n2,
        hysteresis=args.hysteresis,
        rising_region=args.rising_region,
        units=parse_units(args.units, design),
        recuperation=not args.no_recuperation,
        method=args.method,
        max_nlps=args.max_nlps,
    )
    _check_paths(args)
    sol = _solve(design, stiff, task, options, args.verbose)
    if has_result(sol):
        _write_outputs(sol, args)
    if args.json:
        sys.stdout.write(json.dumps(solve_summary(sol), allow_nan=False) + "\n")
    elif has_result(sol):
        sys.stdout.write(format_table(sol) + "\n")
    else:
        sys.stderr.write(f"specta: {format_table(sol)}\n")
    if sol.status == "suboptimal":
        sys.stderr.write(f"specta: warning: not proven optimal: {sol.message}\n")
    return 0 if has_result(sol) else 1

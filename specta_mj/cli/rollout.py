"""``specta rollout``: replay a solution on the MuJoCo model, headless, at 1 ms steps.

Prints energy per unit against the OCP's, the loss ledger and its residual, the link's
tracking error, the lock switches and the speed (or, with ``--json``, one JSON object).
``--out`` writes the rollout log the viewer plays (``specta_mj.rollout_log``). Exit codes:
0 completed, 1 diverged (the log up to that point is still written), 2 bad input.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from specta_mj.exceptions import SolutionFormatError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``rollout`` subcommand."""
    p = subparsers.add_parser(
        "rollout",
        help="replay a solution in MuJoCo: energy, loss ledger, tracking, rollout log",
        description=(
            "Replay a solution written by 'specta solve --out' on the MuJoCo model of its "
            "design (clutches, ratchets, springs, motors, feedback control) and compare "
            "with the OCP's prediction."
        ),
    )
    p.add_argument("solution", metavar="SOLUTION", help="solution JSON (specta solve --out)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="LOG", help="write the rollout log (NPZ) for the viewer")
    p.add_argument(
        "--design",
        metavar="FILE",
        help="design the model is built for (TOML or catalog name); refused if the "
        "solution was solved for another design (default: the solution's)",
    )
    p.add_argument("--model", metavar="XML", help="MJCF model to use instead of building one")
    p.add_argument(
        "--hysteresis",
        type=float,
        metavar="H",
        help="spring hysteresis fraction in the run (default: the solution's option)",
    )
    p.add_argument(
        "--suppress",
        action="append",
        default=[],
        metavar="EQ",
        help="clutch whose engagement fails, e.g. unit1/gamma (fault injection; repeatable)",
    )
    p.add_argument(
        "--stride", type=int, default=10, metavar="N", help="log every N-th step (default 10)"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the subcommand; returns the exit code."""
    from specta_mj.cosim import CosimCfg, rollout
    from specta_mj.design_io import load_design
    from specta_mj.mjcf import load_model_xml
    from specta_mj.rollout_log import save_rollout_log
    from specta_mj.solution import load_solution

    sol = load_solution(args.solution)
    if args.design:
        design = load_design(args.design)
        if design.fingerprint() != sol.design.fingerprint():
            raise SolutionFormatError(
                f"{args.solution!r} was solved for design {sol.design.name!r} (fingerprint "
                f"{sol.design.fingerprint()}), not for {design.name!r} "
                f"(fingerprint {design.fingerprint()}): solve again for this design"
            )
    model = load_model_xml(args.model) if args.model else None
    cfg = CosimCfg(
        hysteresis=args.hysteresis, suppress=tuple(args.suppress), log_stride=args.stride
    )
    res = rollout(sol, cfg=cfg, model=model)
    if args.out:
        save_rollout_log(res.log, args.out)
    if args.json:
        print(json.dumps(_json_ready(res.summary | {"ledger": res.ledger}), allow_nan=False))
    else:
        print(format_report(res.summary, res.ledger))
    if not res.ok:
        sys.stderr.write(f"specta: rollout {res.message}\n")
        return 1
    return 0


def _json_ready(x):
    if isinstance(x, dict):
        return {k: _json_ready(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_json_ready(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def format_report(s: dict, led: dict) -> str:
    """The text report of a rollout."""
    lines = [
        f"rollout of {s['design']} ({s['controller']}): {s['status']}"
        + (f" - {s['message']}" if s["message"] else ""),
        f"  simulated {s['sim_s']:.3f} s in {s['steps']} steps, wall {s['wall_s']:.2f} s "
        f"({s['steps_per_s']:.0f} steps/s, {s['realtime_factor']:.0f}x real time; CPU "
        f"{s['cpu_s']:.2f} s, {s['realtime_factor_cpu']:.0f}x)",
        "",
        f"  {'unit':<8}{'rollout J':>11}{'OCP J':>11}{'diff J':>9}{'Joule':>9}"
        f"{'friction':>9}{'gearing':>9}{'hyst.':>8}{'slip':>8}{'|I|max A':>9}{'|U|max V':>9}",
    ]
    for u in s["units"]:
        u = {k: (0.0 if isinstance(x, float) and abs(x) < 1e-12 else x) for k, x in u.items()}
        lines.append(
            f"  {u['name']:<8}{u['energy_J']:>11.3f}{u['ocp_energy_J']:>11.3f}"
            f"{u['diff_J']:>9.3f}{u['joule_J']:>9.3f}{u['friction_J']:>9.3f}"
            f"{u['gearing_J']:>9.3f}{u['hysteresis_J']:>8.3f}{u['clutch_slip_J']:>8.4f}"
            f"{u['max_abs_current_A']:>9.2f}{u['max_abs_voltage_V']:>9.2f}"
        )
    lines.append(
        f"  {'total':<8}{s['energy_J']:>11.3f}{s['ocp_energy_J']:>11.3f}"
        f"{s['energy_J'] - s['ocp_energy_J']:>9.3f}   ({100 * s['rel_diff']:+.2f} % vs OCP)"
    )
    t = led["totals"]
    lines += [
        "",
        "  ledger [J]: electrical {:.3f} = Joule {:.3f} + friction {:.3f} + gearing {:.3f} + "
        "output gearbox {:.3f} + link damping {:.3f} + hysteresis {:.3f} + clutch slip {:.4f}"
        " + drivetrain {:.4f} + ratchet/stops {:.4f} + d(kinetic) {:.4f} + d(potential) {:.4f}"
        " + d(spring) {:.4f} + residual {:.2e}".format(
            t["energy_J"],
            t["joule_J"],
            t["friction_J"],
            t["gearing_J"],
            t["output_gearbox_J"],
            t["link_damping_J"],
            t["hysteresis_J"],
            t["clutch_slip_J"],
            t["drivetrain_J"],
            t["ratchet_J"],
            t["kinetic_J"],
            t["potential_J"],
            t["spring_stored_J"],
            led["residual_J"],
        ),  # fmt: skip
        f"  ledger residual {100 * s['ledger_residual_rel']:.2e} % of the "
        f"{led['throughput_J']:.3f} J that passed through",
        f"  link tracking: RMS {s['tracking_rms_deg']:.4f} deg, "
        f"max {s['tracking_max_deg']:.4f} deg",
        f"  lock switches: {s['switches']}; steady clutch slip max "
        f"{s['max_steady_slip_rad']:.2e} rad; peak clutch torque "
        f"{max(s['clutch_torque_max_N_m'].values(), default=0.0):.3f} N m",
    ]
    return "\n".join(lines)

"""The optional ``--rollout`` check of a sweep point: replay the optimum in MuJoCo.

Uses :func:`specta_mj.cosim.rollout` with its defaults (the OCP-tracking controller, the
solution's hysteresis). The point's columns ``rollout_*`` say whether the rollout completed
and how far its energy is from the OCP's; a rollout that diverges or raises is recorded
there and does not make the SPECTA point itself fail.
"""

from __future__ import annotations

from typing import Any

from specta_mj.exceptions import SpectaError


def rollout_columns(sol: Any) -> dict:
    """``rollout_*`` columns for an optimal :class:`~specta_mj.solution.Solution`."""
    try:
        from specta_mj.cosim import rollout

        res = rollout(sol)
    except ImportError as e:
        return {"rollout_status": "unavailable", "rollout_message": str(e)}
    except SpectaError as e:
        return {"rollout_status": "error", "rollout_message": f"{type(e).__name__}: {e}"}
    except Exception as e:  # the check must not lose the solved point
        return {"rollout_status": "error", "rollout_message": f"{type(e).__name__}: {e}"}
    s = res.summary
    out = {
        "rollout_status": res.status,
        "rollout_message": res.message,
        "rollout_energy_J": s["energy_J"],
        "rollout_rel_diff": s["rel_diff"],
        "rollout_tracking_rms_deg": s["tracking_rms_deg"],
        "rollout_tracking_max_deg": s["tracking_max_deg"],
        "rollout_ledger_residual_rel": s["ledger_residual_rel"],
        "rollout_max_steady_slip_rad": s["max_steady_slip_rad"],
        "rollout_wall_s": s["wall_s"],
    }
    for u in s["units"]:
        out[f"rollout_{u['name']}.energy_J"] = u["energy_J"]
    return out

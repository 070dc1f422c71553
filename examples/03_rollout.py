"""Solve, then replay the schedule in MuJoCo and compare with the OCP's prediction.

python examples/03_rollout.py
"""

from specta_mj import catalog
from specta_mj.cosim import rollout
from specta_mj.ocp import solve
from specta_mj.task import TaskCfg

sol = solve(catalog.REFERENCE_SPECTA, TaskCfg(theta_level_deg=70, dtheta_deg=10))
result = rollout(sol)
print(result.status, result.message)
for key in ("energy_J", "ocp_energy_J", "rel_diff", "tracking_rms_deg", "ledger_residual_rel"):
    print(f"{key:22s} {result.summary[key]}")

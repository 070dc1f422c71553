"""Energy-optimal control of the reference build at (70 deg, 10 deg, MgL 15 N m).

python examples/01_solve_reference.py
"""

from specta_mj import catalog
from specta_mj.ocp import SolveOptions, solve
from specta_mj.task import TaskCfg

task = TaskCfg(theta_level_deg=70, dtheta_deg=10)
sol = solve(catalog.REFERENCE_SPECTA, task, SolveOptions())
print(sol.status, sol.message)
for unit in sol.units:
    e = unit.energy
    print(
        f"{unit.name:6s} {unit.schedule or '(continuous)':>12s}  E = {e['energy_J']:7.3f} J"
        f"  Joule {e['joule_J']:6.3f}  friction {e['friction_J']:6.3f}"
        f"  gearing {e['gearing_J']:6.3f}"
    )
print(f"SPECTA {sol.totals['energy_J']:.3f} J, stiff {sol.stiff['energy_J']:.3f} J")
print(f"energy balance residual {sol.totals['balance_residual_J']:.2e} J")

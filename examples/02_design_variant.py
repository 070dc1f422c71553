"""A design variant without code changes: a better high-speed gearbox (59 % -> 70 %).

python examples/02_design_variant.py
"""

from specta_mj import catalog
from specta_mj.design_io import with_override
from specta_mj.ocp import SolveOptions, solve
from specta_mj.task import TaskCfg

task = TaskCfg(theta_level_deg=120, dtheta_deg=20)
for eta in (0.59, 0.70, 0.80):
    design = with_override(catalog.REFERENCE_SPECTA, "unit2.gearbox.eta", eta)
    design = with_override(design, "unit3.gearbox.eta", eta)
    sol = solve(design, task, SolveOptions())
    scheds = ", ".join(u.schedule for u in sol.units if u.schedule)
    print(f"eta {eta:.2f}: SPECTA {sol.totals['energy_J']:6.2f} J vs stiff "
          f"{sol.stiff['energy_J']:6.2f} J  ({scheds})")  # fmt: skip

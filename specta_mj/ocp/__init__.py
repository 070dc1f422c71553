"""Energy-optimal control of SPECTA (spec section 5).

``solve(design, task, options)`` returns a :class:`~specta_mj.solution.Solution`;
``OcpSolver(design, options)`` builds the NLPs once for many tasks. Currents are held
constant over each interval (``current_A`` has N1 - 1 values), speeds and winds are at the
N1 nodes. See :mod:`specta_mj.ocp.discretization` and :mod:`specta_mj.ocp.bnb`.
"""

from specta_mj.ocp.options import SolveOptions
from specta_mj.ocp.solver import OcpSolver, solve

__all__ = ["OcpSolver", "SolveOptions", "solve"]

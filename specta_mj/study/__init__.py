"""Design studies: sweeps over task and design parameters, resumable storage, maps, reports.

Stages: :mod:`.grid` (value lists) -> :mod:`.plan` (points) -> :mod:`.runner` (process pool
or Dask) running :mod:`.point` (one SPECTA solve + stiff baseline) -> :mod:`.store` (the
study folder) -> :mod:`.figures` and :mod:`.report`.
"""

from specta_mj.study.grid import parse_set, parse_values
from specta_mj.study.plan import PointSpec, SweepCfg, expand
from specta_mj.study.runner import SweepSummary, run_sweep
from specta_mj.study.store import StudyStore, axes_of, load_plan, load_results

__all__ = [
    "PointSpec",
    "StudyStore",
    "SweepCfg",
    "SweepSummary",
    "axes_of",
    "expand",
    "load_plan",
    "load_results",
    "parse_set",
    "parse_values",
    "run_sweep",
]

"""Slices of a study table: the reference values of the other axes, maps, working points.

Maps are drawn over ``theta_level_deg x dtheta_deg`` with every other axis held at its
*reference* value: ``MgL = 15 N m`` when swept (the spec's reference; else the value closest
to it), ``hysteresis`` one map per value, and for ``design`` and every ``--set`` path the
first value given on the command line (for ``--set`` ranges that start at the catalog value,
e.g. ``unit2.gearbox.eta=0.59:...``, that is the unmodified design). Points of a run that
did not set a ``--set`` path have the value ``None`` there (the design's own value); when
that run came first, ``None`` is the reference. This is our choice; the spec does not say
which slice to show.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from specta_mj.study.plan import TASK_AXES
from specta_mj.study.store import axes_of, is_solved, load_plan, load_results

REFERENCE_MGL = 15.0
"""The spec's reference gravity torque [N m]."""
WORKING_POINTS = ((70, 10), (120, 20))
"""(theta_level, dtheta) [deg] of spec section 6's loss breakdowns."""
LOSS_KINDS = ("joule_J", "friction_J", "gearing_J")
"""The loss columns of each unit (spec 'loss decomposition')."""


@dataclass
class Study:
    """A loaded study: results, planned points, axes and the values of each axis in order."""

    root: str
    df: object
    """pandas DataFrame of :func:`~specta_mj.study.store.load_results`."""
    plan: object
    """pandas DataFrame of :func:`~specta_mj.study.store.load_plan`."""
    axes: list[str]
    values: dict[str, list]
    """Axis -> its values, in the order first given."""

    @property
    def units(self) -> list[str]:
        """Unit names that have loss columns (CT units first, as the solver orders them)."""
        return [c[: -len(".joule_J")] for c in self.df.columns if c.endswith(".joule_J")]

    def reference(self) -> dict:
        """Reference value of every non-task axis except hysteresis (see module docstring)."""
        ref = {}
        for a in self.axes:
            if a in TASK_AXES or a == "hysteresis":
                continue
            vals = self.values[a]
            if a == "MgL":
                ref[a] = min(vals, key=lambda x: abs(float(x) - REFERENCE_MGL))
            else:
                ref[a] = vals[0]
        return ref

    def select(self, frame=None, **fixed):
        """Rows of ``frame`` (default: results) where every given axis has the given value."""
        df = self.df if frame is None else frame
        mask = np.ones(len(df), dtype=bool)
        for a, val in fixed.items():
            mask &= (df[a].isna() if val is None else df[a] == val).to_numpy()
        return df[mask]


def load_study(root: str) -> Study:
    """Results, plan and axis values of a study folder (raises SolutionFormatError)."""
    df = load_results(root)
    plan = load_plan(root)
    axes = axes_of(root)
    values = {}
    for a in axes:
        seen: list = []
        for frame in (plan, df):
            column = frame[a].tolist() if a in frame else [None] * len(frame)
            for x in column:
                x = None if x is None or x != x else x  # a run that did not set this path
                if x not in seen:
                    seen.append(x)
        if a in TASK_AXES or a in ("MgL", "hysteresis"):
            seen = sorted((x for x in seen if x is not None), key=float)
        values[a] = seen
    return Study(root=root, df=df, plan=plan, axes=axes, values=values)


@dataclass
class MapGrid:
    """A quantity over theta_level x dtheta; NaN where not available."""

    theta_level_deg: np.ndarray
    dtheta_deg: np.ndarray
    value: np.ndarray
    """(n_theta, n_dtheta)."""
    failed: np.ndarray
    """Boolean, the point is stored with a failure status."""
    missing: np.ndarray
    """Boolean, the point is not stored (planned but not computed yet, or never planned)."""


def map_grid(study: Study, column: str, fixed: dict) -> MapGrid:
    """Values of ``column`` at ``fixed`` coordinates over the task grid of the study."""
    th = np.array(study.values["theta_level_deg"], dtype=float)
    dth = np.array(study.values["dtheta_deg"], dtype=float)
    value = np.full((len(th), len(dth)), np.nan)
    failed = np.zeros_like(value, dtype=bool)
    missing = np.ones_like(value, dtype=bool)
    rows = study.select(**fixed)
    for _, r in rows.iterrows():
        i = int(np.argmin(np.abs(th - float(r["theta_level_deg"]))))
        j = int(np.argmin(np.abs(dth - float(r["dtheta_deg"]))))
        missing[i, j] = False
        if not is_solved(r["status"]) and not column.startswith("stiff_"):
            failed[i, j] = True
            continue
        if column in r and r[column] is not None:
            try:
                value[i, j] = float(r[column])
            except (TypeError, ValueError):
                pass
    return MapGrid(theta_level_deg=th, dtheta_deg=dth, value=value, failed=failed, missing=missing)


def nearest_point(study: Study, theta_level: float, dtheta: float) -> tuple:
    """The grid's (theta_level, dtheta) closest to the requested working point [deg]."""
    th = min(study.values["theta_level_deg"], key=lambda x: abs(float(x) - theta_level))
    dth = min(study.values["dtheta_deg"], key=lambda x: abs(float(x) - dtheta))
    return th, dth


def row_at(study: Study, fixed: dict):
    """The single stored row at ``fixed`` coordinates, or None."""
    rows = study.select(**fixed)
    return None if rows.empty else rows.iloc[0]

"""The study folder: one file per finished point, written atomically; loaders for pandas.

Layout (``format = "specta-study"``, ``format_version = 1``; see ``docs/studies.md``)::

    DIR/study.json            manifest: format, version, every sweep run on this folder
                              (argv, time, configuration, planned points with key + coords)
    DIR/points/<key>.json     one finished point: a flat JSON object, one row of the table
                              (coordinates, status, message, energies, losses, recruitment)
    DIR/solutions/<key>.json  the point's SPECTA solution (specta-solution v1, see
                              specta_mj/solution.py), only for points that solved
    DIR/results.csv           snapshot of the table, rewritten after each sweep (derived;
                              points/ is the authority)

``<key>`` is a hash of the point's inputs (:func:`specta_mj.study.plan.point_key`). A point
is *done* exactly when ``points/<key>.json`` exists: its solution is written first, both via
a temporary file and ``os.replace``, so a sweep killed at any instant (even ``kill -9``)
leaves only complete points, and a restart with the same command computes the rest.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from specta_mj.exceptions import SolutionFormatError
from specta_mj.fileio import write_json_atomic
from specta_mj.study.plan import FIXED_AXES, PointSpec, SweepCfg

FORMAT = "specta-study"
FORMAT_VERSION = 1
SOLVED = ("optimal", "suboptimal")
"""Statuses of a point that has a SPECTA solution (``suboptimal``: the solver's NLP budget
ran out, ``bound_gap_J`` says how far from proven); every other status is a failure."""


def is_solved(status) -> bool:
    """True for a status in :data:`SOLVED`."""
    return status in SOLVED


STALE_TMP_S = 3600.0
"""Temporary files older than this are leftovers of a killed sweep and are removed."""


class StudyStore:
    """Reads and writes one study folder (see the module docstring for the layout)."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        self.points_dir = self.root / "points"
        self.solutions_dir = self.root / "solutions"

    @property
    def manifest_path(self) -> Path:
        """``DIR/study.json``."""
        return self.root / "study.json"

    def manifest(self) -> dict:
        """The manifest (a fresh one if the folder has none yet).

        Raises:
            SolutionFormatError: the manifest is corrupt or of another format or version.
        """
        if not self.manifest_path.exists():
            return {"format": FORMAT, "format_version": FORMAT_VERSION, "runs": []}
        try:
            m = json.loads(self.manifest_path.read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise SolutionFormatError(f"{str(self.manifest_path)!r}: unreadable ({e})") from None
        if not isinstance(m, dict) or m.get("format") != FORMAT:
            raise SolutionFormatError(
                f"{str(self.manifest_path)!r}: not a {FORMAT!r} manifest; choose another --out"
            )
        if m.get("format_version") != FORMAT_VERSION:
            raise SolutionFormatError(
                f"{str(self.manifest_path)!r}: format_version = {m.get('format_version')!r}, "
                f"this specta-mj reads version {FORMAT_VERSION}"
            )
        return m

    def begin_run(self, cfg: SweepCfg, points: list[PointSpec], argv: list[str]) -> None:
        """Record a sweep run in the manifest (creating the folder) and tidy leftovers."""
        m = self.manifest()
        m["runs"].append(
            {
                "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                "argv": list(argv),
                "config": cfg.as_dict(),
                "axes": [a.name for a in cfg.axes()],
                "points": [{"key": p.key, **p.coords} for p in points],
            }
        )
        write_json_atomic(self.manifest_path, m)
        self.points_dir.mkdir(parents=True, exist_ok=True)
        self.solutions_dir.mkdir(parents=True, exist_ok=True)
        now = time.time()
        for d in (self.points_dir, self.solutions_dir, self.root):
            for tmp in d.glob(".*.tmp"):
                if now - tmp.stat().st_mtime > STALE_TMP_S:
                    tmp.unlink(missing_ok=True)

    def done(self) -> dict[str, str]:
        """Key -> status of every stored point."""
        out = {}
        for rec in self.records():
            out[rec["key"]] = rec.get("status", "")
        return out

    def records(self) -> list[dict]:
        """Every stored point record (order of keys)."""
        recs = []
        for p in sorted(self.points_dir.glob("*.json")):
            try:
                recs.append(json.loads(p.read_text()))
            except (OSError, json.JSONDecodeError) as e:
                raise SolutionFormatError(f"{str(p)!r}: corrupt point record ({e})") from None
        return recs

    def put(self, key: str, record: dict, solution: dict | None) -> None:
        """Store one finished point: solution first, then the record that marks it done."""
        sol_path = self.solutions_dir / f"{key}.json"
        if solution is not None:
            write_json_atomic(sol_path, solution)
        else:
            sol_path.unlink(missing_ok=True)
        write_json_atomic(self.points_dir / f"{key}.json", record)

    def solution_path(self, key: str) -> Path:
        """Where the solution of point ``key`` is (may not exist)."""
        return self.solutions_dir / f"{key}.json"


def axes_of(root: str | Path) -> list[str]:
    """Coordinate columns of a study: the fixed axes, then every ``--set`` path used."""
    axes = list(FIXED_AXES)
    for run in StudyStore(root).manifest()["runs"]:
        axes += [a for a in run["axes"] if a not in axes]
    return axes


def load_results(root: str | Path):
    """The study as a pandas DataFrame, one row per finished point (failed ones included).

    Columns: ``key``, the coordinates (:func:`axes_of`), ``status``, ``message``, then the
    record's other fields (``specta_energy_J``, ``stiff_energy_J``, ``gain_energy_J``,
    ``<unit>.joule_J``, ...; see ``docs/studies.md``). Rows are sorted by the coordinates.
    For xarray: ``load_results(d).set_index(axes_of(d)).to_xarray()`` (needs xarray).

    Raises:
        SolutionFormatError: not a study folder, or a corrupt file in it.
    """
    import pandas as pd

    store = StudyStore(root)
    if not store.manifest_path.exists():
        raise SolutionFormatError(f"{str(root)!r} is not a study folder (no study.json)")
    axes = axes_of(root)
    df = pd.DataFrame.from_records(store.records())
    if df.empty:
        return pd.DataFrame(columns=["key", *axes, "status", "message"])
    df = fill_unset(df, root, axes)
    first = ["key", *axes, "status", "message"]
    df = df[first + [c for c in df.columns if c not in first]]
    return df.sort_values(axes, kind="stable", key=_sort_key).reset_index(drop=True)


def _sort_key(col):
    """Numbers sort numerically, other values as text, missing last."""
    import pandas as pd

    num = pd.to_numeric(col, errors="coerce")
    return num if num.notna().all() else col.astype(str)


def load_plan(root: str | Path):
    """Every planned point of every run on the folder (``key`` + coordinates), deduplicated."""
    import pandas as pd

    rows = {}
    for run in StudyStore(root).manifest()["runs"]:
        for p in run["points"]:
            rows[p["key"]] = p
    plan = pd.DataFrame.from_records(list(rows.values()))
    return fill_unset(plan, root, axes_of(root)) if not plan.empty else plan


def fill_unset(df, root: str | Path, axes: list[str]):
    """Fill the ``--set`` coordinates of points from runs that did not set that path with
    the value in their design (so runs of one folder line up), where it can be found."""
    paths = [a for a in axes if a not in FIXED_AXES]
    for a in axes:
        if a not in df:
            df[a] = None
    holes = [a for a in paths if df[a].isna().any()]
    if not holes:
        return df
    from specta_mj.exceptions import SpectaError
    from specta_mj.study.plan import expand, path_value

    designs = {}
    for run in StudyStore(root).manifest()["runs"]:
        try:
            designs.update({p.key: p.design for p in expand(SweepCfg.from_dict(run["config"]))})
        except (SpectaError, TypeError):  # a design file moved away: leave its holes
            continue
    df = df.astype({a: object for a in holes})
    for a in holes:
        for i in df.index[df[a].isna()]:
            design = designs.get(df.at[i, "key"])
            try:
                df.at[i, a] = path_value(design, a) if design is not None else None
            except SpectaError:
                pass
    return df


def write_table(root: str | Path) -> Path:
    """Rewrite ``DIR/results.csv`` from the stored points; returns its path."""
    from specta_mj.fileio import write_bytes_atomic

    path = Path(root) / "results.csv"
    write_bytes_atomic(path, load_results(root).to_csv(index=False).encode())
    return path

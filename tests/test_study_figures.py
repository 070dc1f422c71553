"""Figures and report of a partial study (stand-in SPECTA numbers, real stiff baseline)."""

import re

import numpy as np
import pytest

from specta_mj.exceptions import SolutionFormatError
from specta_mj.study.figures import write_figures
from specta_mj.study.plan import SweepCfg, expand
from specta_mj.study.point import PointOutcome, base_record, stiff_columns
from specta_mj.study.report import write_report
from specta_mj.study.runner import run_sweep
from specta_mj.study.slices import load_study, map_grid
from specta_mj.study.store import StudyStore

UNITS = ("unit1", "unit2", "unit3")


def stand_in(spec):
    """Each unit carries a share of the stiff losses; unit2 joins above 100 deg."""
    rec = base_record(spec)
    rec.update(stiff_columns(spec))
    th, dth = spec.coords["theta_level_deg"], spec.coords["dtheta_deg"]
    if (th, dth) == (40, 10):
        rec.update(status="infeasible", message="stand-in: I_nom exceeded")
        return PointOutcome(key=spec.key, record=rec)
    f = 0.7 + spec.coords["hysteresis"]
    rec.update(status="optimal", message="", recruited="unit1" if th <= 100 else "unit1,unit2")
    for kind in ("joule_J", "friction_J", "gearing_J"):
        for u in UNITS:
            rec[f"{u}.{kind}"] = f * rec[f"stiff_{kind}"] / 3
    for s in ("energy_J", "energy_no_regen_J"):
        rec[f"specta_{s}"] = f * rec[f"stiff_{s}"]
        rec[f"gain_{s}"] = rec[f"stiff_{s}"] - rec[f"specta_{s}"]
    rec["unit1.schedule"], rec["unit2.schedule"] = "CDDDDDDC", "LLLLLLLL"
    return PointOutcome(key=spec.key, record=rec)


@pytest.fixture(scope="module")
def partial_study(tmp_path_factory):
    root = tmp_path_factory.mktemp("study")
    cfg = SweepCfg(
        theta_level_deg=(0, 40, 70, 120, 160),
        dtheta_deg=(0, 10, 20),
        MgL=(10, 15),
        hysteresis=(0.0, 0.1),
        options={"N1": 60},
    )
    points = expand(cfg)
    store = StudyStore(root)
    store.begin_run(cfg, points, ["test"])
    todo = [p for p in points if (p.coords["theta_level_deg"], p.coords["dtheta_deg"]) != (160, 20)]
    run_sweep(todo, store, point_fn=stand_in, workers=0, progress=False)
    return root


def test_map_grid_marks_failed_and_missing(partial_study):
    study = load_study(str(partial_study))
    g = map_grid(
        study, "gain_energy_J", {"MgL": 15, "hysteresis": 0.0, "design": "specta-reference"}
    )
    assert g.value.shape == (5, 3)
    assert g.failed[1, 1] and np.isnan(g.value[1, 1])  # (40, 10)
    assert g.missing[4, 2] and not g.missing[:4].any()  # (160, 20) never computed
    stiff = map_grid(
        study, "stiff_energy_J", {"MgL": 15, "hysteresis": 0.0, "design": "specta-reference"}
    )
    assert np.isfinite(stiff.value[1, 1])  # the stiff twin is shown where SPECTA failed
    ok = np.isfinite(g.value)
    np.testing.assert_allclose(g.value[ok], 0.3 * stiff.value[ok])


def test_every_figure_written_as_png_and_pdf(partial_study, tmp_path):
    paths = write_figures(partial_study, tmp_path)
    stems = {p.stem for p in paths}
    for stem in (
        "energy_map_h0",
        "energy_map_h0p1",
        "energy_map_h0_noregen",
        "hysteresis_diff_h0p1",
        "recruited_h0",
        "losses",
        "sensitivity_MgL",
    ):
        assert stem in stems
        assert (tmp_path / f"{stem}.png").stat().st_size > 1000
        assert (tmp_path / f"{stem}.pdf").read_bytes().startswith(b"%PDF")


def test_report_tables_are_the_stored_numbers(partial_study):
    text = write_report(partial_study).read_text()
    study = load_study(str(partial_study))
    assert "from 56 stored points: 52 solved, 4 failed, 4 planned but not computed" in text
    r = study.select(theta_level_deg=70, dtheta_deg=10, MgL=15, hysteresis=0.0).iloc[0]
    row = re.search(
        r"^\| 70 \| 10 \| 0\.0 \| ([\d.]+) \| [\d.]+ \| ([\d.]+) \| ([\d.]+) \|", text, re.M
    )
    assert row is not None
    assert float(row[1]) == pytest.approx(r.specta_energy_J, abs=0.006)
    assert float(row[2]) == pytest.approx(r.stiff_energy_J, abs=0.006)
    assert float(row[3]) == pytest.approx(r.stiff_energy_J - r.specta_energy_J, abs=0.011)
    assert "| 40 | 10 | 10 | 0.0 | infeasible | stand-in: I_nom exceeded |" in text
    assert "![losses](figures/losses.png)" in text
    assert (partial_study / "figures" / "losses.png").exists()


def test_plotting_a_folder_that_is_no_study_says_so(tmp_path):
    with pytest.raises(SolutionFormatError, match="is not a study folder"):
        write_figures(tmp_path)


def test_runs_with_other_axes_line_up_in_one_folder(tmp_path):
    """A point shared by two runs is stored once; unset --set paths take the design's value."""
    store = StudyStore(tmp_path)
    runs = [
        SweepCfg(MgL=(10, 15), options={"N1": 60}),
        SweepCfg(overrides=(("unit2.gearbox.eta", (0.59, 0.7)),), options={"N1": 60}),
    ]
    summaries = []
    for cfg in runs:
        points = expand(cfg)
        store.begin_run(cfg, points, ["test"])
        summaries.append(run_sweep(points, store, point_fn=stand_in, workers=0, progress=False))
    assert (summaries[1].skipped, summaries[1].computed) == (1, 1)  # (MgL 15, eta 0.59)
    study = load_study(str(tmp_path))
    df = study.df
    assert len(df) == 3 and df.key.is_unique
    assert sorted(zip(df.MgL, df["unit2.gearbox.eta"], strict=True)) == [
        (10, 0.59),
        (15, 0.59),
        (15, 0.7),
    ]
    assert study.reference() == {"MgL": 15, "design": "specta-reference", "unit2.gearbox.eta": 0.59}

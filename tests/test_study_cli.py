"""`specta sweep / plot / report` end to end with the real OCP (small N1), and bad input."""

import pytest

from specta_mj.cli import main
from specta_mj.study.report import loss_differences
from specta_mj.study.store import load_results

FAST = ["--n1", "60", "--no-progress"]


def one_line_error(capsys, argv):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("specta: error: ")
    return err.strip()


def test_malformed_range_and_unknown_path_name_themselves(capsys, tmp_path):
    out = str(tmp_path / "s")
    err = one_line_error(capsys, ["sweep", "--theta-level", "0:170", "--out", out])
    assert err.startswith("specta: error: --theta-level = '0:170' is invalid: allowed START:")
    err = one_line_error(capsys, ["sweep", "--set", "unit2.gearbox.etta=0.7", "--out", out])
    assert "--set unit2.gearbox.etta = 'unit2.gearbox.etta' is invalid" in err
    assert "eta" in err
    err = one_line_error(capsys, ["sweep", "--set", "unit2.gearbox.eta=0.8:1.2:0.2", "--out", out])
    assert err == "specta: error: --set unit2.gearbox.eta = 1.2 is invalid: allowed (0, 1]"
    assert not (tmp_path / "s").exists()  # refused before anything was written
    err = one_line_error(capsys, ["plot", str(tmp_path)])
    assert err.endswith("is not a study folder (no study.json)")


def test_failing_point_is_stored_with_reason_and_counted(capsys, tmp_path):
    argv = ["sweep", "--theta-level", "90", "--dtheta", "5", "--mgl", "15,60", "--workers", "0"]
    assert main([*argv, *FAST, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "2 points, 0 already stored, 2 computed (1 failed)" in out
    assert "1 ok, 1 failed in total (1 beyond_limits)" in out
    df = load_results(tmp_path).set_index("MgL")
    assert df.loc[15, "status"] == "optimal"
    assert df.loc[60, "status"] == "beyond_limits"
    assert df.loc[60, "message"].startswith("MgL = 60 N m is beyond the limits")
    # the stiff twin is still evaluated where SPECTA cannot do the task (it has 39.5 N m)
    assert df.loc[60, "stiff_violations"] != ""
    # SPECTA's ledger at the solved point: gain = stiff - SPECTA, units sum to the total
    r = df.loc[15]
    assert r.gain_energy_J == pytest.approx(r.stiff_energy_J - r.specta_energy_J)
    units = sum(r[f"unit{i}.energy_J"] for i in (1, 2, 3))
    assert units == pytest.approx(r.specta_energy_J, rel=1e-9, abs=1e-9)
    assert (tmp_path / "solutions" / f"{r.key}.json").exists()
    # both deliver the same work to the link: the gain is exactly the losses SPECTA saves
    saved = loss_differences(r, ["unit1", "unit2", "unit3"])
    assert saved[-1] == pytest.approx(r.gain_energy_J, abs=0.02)


def test_rollout_check_is_stored(capsys, tmp_path):
    argv = ["sweep", "--theta-level", "90", "--dtheta", "5", "--rollout", "--workers", "0"]
    assert main([*argv, *FAST, "--out", str(tmp_path)]) == 0
    r = load_results(tmp_path).iloc[0]
    assert r.status == "optimal" and r.rollout_status == "completed"
    assert abs(r.rollout_ledger_residual_rel) < 1e-6
    assert r.rollout_energy_J == pytest.approx(r.specta_energy_J, rel=0.1)


def test_sweep_on_a_dask_cluster_then_plot_and_report(capsys, tmp_path):
    distributed = pytest.importorskip("distributed")
    grid = ["--theta-level", "60,120", "--dtheta", "10", "--hysteresis", "0,0.1"]
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        argv = ["sweep", *grid, *FAST, "--scheduler", cluster.scheduler_address]
        assert main([*argv, "--out", str(tmp_path / "dask")]) == 0
    assert "4 points, 0 already stored, 4 computed (0 failed)" in capsys.readouterr().out
    assert main(["sweep", *grid, *FAST, "--workers", "0", "--out", str(tmp_path / "local")]) == 0
    a, b = load_results(tmp_path / "dask"), load_results(tmp_path / "local")
    assert list(a.key) == list(b.key)
    assert a.specta_energy_J.tolist() == pytest.approx(b.specta_energy_J.tolist(), rel=1e-9)
    assert main(["report", str(tmp_path / "dask"), "--at", "60,10"]) == 0
    text = (tmp_path / "dask" / "report.md").read_text()
    assert "from 4 stored points: 4 solved, 0 failed, 0 planned but not computed" in text
    for stem in ("energy_map_h0", "hysteresis_diff_h0p1", "losses", "histories_60_10_h0"):
        assert (tmp_path / "dask" / "figures" / f"{stem}.png").exists()
        assert (tmp_path / "dask" / "figures" / f"{stem}.pdf").exists()

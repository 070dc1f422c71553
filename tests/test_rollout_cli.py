"""``specta rollout``: JSON summary, rollout log, text report, refusals of bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from test_cosim_fixture import hand_solution

from specta_mj.cli import main
from specta_mj.exceptions import SolutionFormatError
from specta_mj.rollout_log import ARRAY_KEYS, FORMAT_VERSION, load_rollout_log
from specta_mj.solution import save_solution

ROOT = Path(__file__).resolve().parent.parent
BENCH = str(ROOT / "scenes/bench_unit1.toml")
XML = str(ROOT / "models/specta.xml")


@pytest.fixture(scope="module")
def solution_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sol") / "hand.json"
    save_solution(hand_solution({"unit1": "CDDDDDDC"}), path)
    return path


def test_json_summary_and_log(solution_file, tmp_path, capsys):
    log_path = tmp_path / "run.npz"
    assert main(["rollout", str(solution_file), "--json", "--out", str(log_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    for k in ("energy_J", "ocp_energy_J", "rel_diff", "tracking_rms_deg", "ledger_residual_rel",
              "switches", "units", "wall_s", "realtime_factor"):  # fmt: skip
        assert k in out, k
    assert [u["name"] for u in out["units"]] == ["unit1", "unit2", "unit3"]
    assert out["switches"] == 2 and abs(out["rel_diff"]) <= 0.03
    log = load_rollout_log(log_path)
    assert set(ARRAY_KEYS) <= set(log.arrays)
    t = log["time_s"]
    assert t[0] == 0.0 and t[-1] == pytest.approx(50.0)
    n = len(t)
    assert log["qpos"].shape == (n, 9) and log["eq_active"].shape == (n, 8)
    assert log["lock_state"].shape == (n, 2, 3) and log["energy_J"].shape == (n, 3)
    assert log.meta["equalities"][0] == "unit1/psi" and log.meta["stride"] == 10
    # lock_state and eq_active tell the same story: psi of unit1 engaged while charging.
    np.testing.assert_array_equal(log["lock_state"][:, 0, 0], log["eq_active"][:, 0])
    assert log.ledger["residual_rel"] == out["ledger_residual_rel"]


def test_text_report(solution_file, capsys):
    assert main(["rollout", str(solution_file)]) == 0
    out = capsys.readouterr().out
    assert "rollout of specta-reference (ocp-tracking): completed" in out
    assert "ledger residual" in out and "lock switches: 2" in out


def test_missing_and_foreign_files_are_refused(tmp_path, solution_file, capsys):
    assert main(["rollout", str(tmp_path / "none.json")]) == 2
    assert "does not exist" in capsys.readouterr().err
    old = json.loads(solution_file.read_text())
    old["format_version"] = 99
    (tmp_path / "v99.json").write_text(json.dumps(old))
    assert main(["rollout", str(tmp_path / "v99.json")]) == 2
    assert "format_version = 99, this specta-mj reads version 1" in capsys.readouterr().err
    assert main(["rollout", str(solution_file), "--design", BENCH]) == 2
    err = capsys.readouterr().err
    assert err.startswith("specta: error: ") and "was solved for design 'specta-reference'" in err
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody>")
    assert main(["rollout", str(solution_file), "--model", str(bad)]) == 2
    assert "valid MJCF" in capsys.readouterr().err


def test_rollout_log_of_another_version_is_refused(tmp_path):
    p = tmp_path / "old.npz"
    np.savez(p, format=np.array("specta-rollout"), format_version=np.array(FORMAT_VERSION + 1))
    with pytest.raises(SolutionFormatError, match="format_version = 2, this specta-mj reads"):
        load_rollout_log(p)
    np.savez(p, format=np.array("something-else"), format_version=np.array(1))
    with pytest.raises(SolutionFormatError, match="format = 'something-else', expected"):
        load_rollout_log(p)


def test_checked_in_model_can_be_used_and_must_fit(solution_file, tmp_path, capsys):
    assert main(["rollout", str(solution_file), "--model", XML, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "completed"
    sol = json.loads(solution_file.read_text())
    sol["task"]["load"]["MgL"] = 12.0
    (tmp_path / "mgl12.json").write_text(json.dumps(sol))
    assert main(["rollout", str(tmp_path / "mgl12.json"), "--model", XML]) == 2
    assert "differs from the model's load" in capsys.readouterr().err


def test_divergence_exits_1_and_keeps_the_log(solution_file, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo writes its warning to MUJOCO_LOG.TXT in the cwd
    sol = json.loads(solution_file.read_text())
    k = 50  # interval 50 of the 250-interval grid starts at t = 10 s
    sol["units"][-1]["current_A"][k] = float("nan")
    bad = tmp_path / "nan.json"
    bad.write_text(json.dumps(sol))
    log_path = tmp_path / "nan.npz"
    assert main(["rollout", str(bad), "--out", str(log_path)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("specta: rollout diverged at t = 10.")
    log = load_rollout_log(log_path)
    assert log.meta["status"] == "diverged"
    assert 9.9 < log["time_s"][-1] < 10.2

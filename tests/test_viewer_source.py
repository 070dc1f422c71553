"""``specta view`` inputs: file kinds by content, one-line refusals, the port."""

from __future__ import annotations

import json
import socket

import numpy as np
import pytest
from test_viewer_fixtures import reference_log

from specta_mj.cli import main
from specta_mj.exceptions import ConfigError, SolutionFormatError
from specta_mj.rollout_log import save_rollout_log
from specta_mj.viewer.gui import check_port, start_server
from specta_mj.viewer.source import open_source, sniff


@pytest.fixture(scope="module")
def log_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("logs") / "ref.bin"  # no telling extension on purpose
    save_rollout_log(reference_log(T=201), path)
    return path


def test_log_is_recognised_by_content_and_mapped(log_path):
    assert sniff(log_path) == "rollout"
    model, rec = open_source(log_path)
    assert rec.ct_names == ("unit1", "unit2") and rec.unit_names[-1] == "unit3"
    assert rec.qpos.shape == (201, model.nq)
    assert rec.modes(0) == "CL" and rec.modes(100) == "DL"
    # Gauge top is the spring's full length: 10 turns.
    assert rec.spring_full_rad == pytest.approx([20 * np.pi, 20 * np.pi])


def _err(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1, err
    return err


def test_missing_file_is_one_line(capsys, tmp_path):
    err = _err(capsys, ["view", str(tmp_path / "nope.npz")])
    assert err == f"specta: error: {str(tmp_path / 'nope.npz')!r} does not exist\n"


def test_corrupt_files_are_one_line(capsys, tmp_path):
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"\x00\x01garbage")
    assert "is neither a 'specta-solution' JSON nor a 'specta-rollout' NPZ" in _err(
        capsys, ["view", str(junk)]
    )
    broken_zip = tmp_path / "broken.npz"
    broken_zip.write_bytes(b"PK\x03\x04" + b"\x00" * 40)
    assert "is not a readable NPZ" in _err(capsys, ["view", str(broken_zip)])
    bad_json = tmp_path / "bad.json"
    bad_json.write_text('{"format": "specta-solution", ')
    assert "is not valid JSON" in _err(capsys, ["view", str(bad_json)])
    empty = tmp_path / "empty.json"
    empty.write_bytes(b"")
    assert "(the file is empty)" in _err(capsys, ["view", str(empty)])


def test_other_format_or_version_is_refused(capsys, tmp_path):
    other = tmp_path / "study.json"
    other.write_text(json.dumps({"format": "specta-study", "format_version": 1}))
    assert "format = 'specta-study'; specta view reads a 'specta-solution' JSON" in _err(
        capsys, ["view", str(other)]
    )
    log = reference_log(T=11)
    path = tmp_path / "v2.npz"
    save_rollout_log(log, path)
    with np.load(path) as z:
        data = dict(z)
    data["format_version"] = np.array(2)
    np.savez_compressed(path, **data)
    assert "format_version = 2, this specta-mj reads version 1" in _err(capsys, ["view", str(path)])
    sol = tmp_path / "sol.json"
    sol.write_text(json.dumps({"format": "specta-solution", "format_version": 9}))
    assert "format_version = 9" in _err(capsys, ["view", str(sol)])


def test_log_of_another_model_is_refused(capsys, tmp_path):
    log = reference_log(T=11)
    log.arrays["qpos"] = log.arrays["qpos"][:, :4]
    path = tmp_path / "short.npz"
    save_rollout_log(log, path)
    assert "qpos has 4 columns, the design's model has nq = 9" in _err(capsys, ["view", str(path)])


def test_bad_arguments_are_one_line(capsys, log_path):
    assert "--port = 70000 is invalid" in _err(capsys, ["view", str(log_path), "--port", "70000"])
    assert "a solution JSON or rollout log, or --live" in _err(capsys, ["view"])
    assert "--host = '10.255.255.1' is invalid: allowed an address of this machine" in _err(
        capsys, ["view", str(log_path), "--host", "10.255.255.1"]
    )
    assert "SOLUTION_OR_LOG" in _err(capsys, ["view", str(log_path), "--live"])
    with pytest.raises(ConfigError, match=r"--port = -1 is invalid"):
        check_port(-1)
    with pytest.raises(SolutionFormatError, match="is a folder"):
        sniff(log_path.parent)


def test_port_in_use_moves_to_the_next_free_one(capsys):
    with socket.socket() as s:
        s.bind(("0.0.0.0", 0))
        s.listen()
        busy = s.getsockname()[1]
        server = start_server(busy)
        try:
            assert server.get_port() > busy
            out = capsys.readouterr().out
            assert f"port {busy} is in use, using port {server.get_port()}" in out
        finally:
            server.stop()


def test_solution_is_rolled_out_first(tmp_path):
    """A solution JSON is replayed by the co-simulation, then played (reference point)."""
    from specta_mj import catalog
    from specta_mj.ocp import solve
    from specta_mj.solution import save_solution
    from specta_mj.task import TaskCfg

    sol = solve(catalog.REFERENCE_SPECTA, TaskCfg(theta_level_deg=70.0, dtheta_deg=10.0))
    assert sol.ok, sol.message
    path = tmp_path / "reference.json"
    save_solution(sol, path)
    assert sniff(path) == "solution"
    model, rec = open_source(path)
    assert rec.qpos.shape[1] == model.nq and rec.duration_s == pytest.approx(50.0)
    # The rollout follows the solution's schedule: segment k of unit u has its letter.
    edges = sol.segment_edges_s
    for u, name in enumerate(rec.ct_names):
        schedule = sol.unit(name).schedule
        for k, letter in enumerate(schedule):
            mid = 0.5 * (edges[k] + edges[k + 1])
            assert rec.modes(rec.frame_at(mid))[u] == letter
    # Its cumulative energy ends near the solution's (same task, simulated drivetrain).
    assert rec.energy_J[-1].sum() == pytest.approx(sol.totals["energy_J"], rel=0.05)


def test_diverged_log_plays_with_a_warning(capsys, tmp_path):
    log = reference_log(T=21)
    log.meta.update(status="diverged", message="diverged at t = 1.000 s: NaN in the state")
    path = tmp_path / "diverged.npz"
    save_rollout_log(log, path)
    _, rec = open_source(path)
    assert rec.n_frames == 21
    err = capsys.readouterr().err
    assert "warning" in err and "diverged at t = 1.000 s: NaN in the state" in err

"""`specta sweep` with the real OCP, killed with SIGKILL mid-way and resumed by the same
command, stores exactly what an uninterrupted sweep stores: nothing lost, nothing twice."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd

from specta_mj.study.store import load_results

GRID = ["--theta-level", "40:140:20", "--dtheta", "10,20", "--n1", "60", "--workers", "2"]
VOLATILE = {"point_time_s", "worker", "solve_time_s"}
CLI = "from specta_mj.cli import main; raise SystemExit(main())"


def sweep(out, **kw):
    cmd = [sys.executable, "-c", CLI, "sweep", *GRID, "--no-progress", "--out", str(out)]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def records(out):
    d = out / "points"
    return {p.name: p.read_bytes() for p in d.glob("*.json")} if d.exists() else {}


def assert_same_results(a: pd.DataFrame, b: pd.DataFrame):
    assert list(a.columns) == list(b.columns)
    assert list(a.key) == list(b.key)
    for col in a.columns:
        if col in VOLATILE:
            continue
        x, y = a[col], b[col]
        if pd.api.types.is_float_dtype(x):
            np.testing.assert_allclose(x, y, rtol=1e-9, atol=1e-12, err_msg=col)
        else:
            assert x.tolist() == y.tolist(), col


def test_kill_9_then_same_command_resumes_to_the_uninterrupted_result(tmp_path):
    killed = tmp_path / "killed"
    proc = sweep(killed, start_new_session=True)
    deadline = time.monotonic() + 300
    while len(records(killed)) < 3:
        assert proc.poll() is None, f"sweep ended before the kill: {proc.communicate()}"
        assert time.monotonic() < deadline
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)  # driver, forkserver and workers, no clean-up
    proc.wait()
    before = records(killed)
    assert 3 <= len(before) < 12

    resumed = sweep(killed)
    out, err = resumed.communicate(timeout=600)
    assert resumed.returncode == 0, err
    assert f"12 points, {len(before)} already stored, {12 - len(before)} computed (0 failed)" in out
    after = records(killed)
    assert all(after[k] == v for k, v in before.items())  # stored points not recomputed
    assert len(after) == 12

    straight = sweep(tmp_path / "straight")
    _, err = straight.communicate(timeout=600)
    assert straight.returncode == 0, err
    a, b = load_results(killed), load_results(tmp_path / "straight")
    assert a.key.is_unique and len(a) == 12
    assert (a.status == "optimal").all()
    assert_same_results(a, b)

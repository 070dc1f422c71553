"""The sweep engine with an injected point function: storage, failures, resume, Dask.

The point function here uses the real stiff baseline and a stand-in for the SPECTA energy,
so these tests exercise the engine (pool, store, resume, cluster) independently of the OCP.
"""

import os
import time

import pandas as pd
import pytest

from specta_mj.study.plan import SweepCfg, expand
from specta_mj.study.point import PointOutcome, base_record, stiff_columns
from specta_mj.study.runner import run_sweep
from specta_mj.study.store import StudyStore, load_plan, load_results

VOLATILE = ("point_time_s", "worker", "solve_time_s")


def fake_point(spec):
    """Stiff baseline for real; SPECTA stand-in; theta 20 infeasible; theta 30 raises."""
    time.sleep(float(os.environ.get("SPECTA_FAKE_SLEEP", "0")))
    th = spec.coords["theta_level_deg"]
    if th == 30:
        raise RuntimeError("stand-in crash")
    rec = base_record(spec)
    rec.update(stiff_columns(spec))
    if th == 20:
        rec.update(status="infeasible", message="stand-in: torque bound")
        return PointOutcome(key=spec.key, record=rec)
    rec.update(status="optimal", message="")
    rec["specta_energy_J"] = 0.5 * rec["stiff_energy_J"] + spec.coords["dtheta_deg"]
    rec["gain_energy_J"] = rec["stiff_energy_J"] - rec["specta_energy_J"]
    rec["point_time_s"] = 0.0
    return PointOutcome(key=spec.key, record=rec, solution={"stand_in": True, "th": th})


def _cfg():
    return SweepCfg(theta_level_deg=(0, 10, 20, 30, 40), dtheta_deg=(0, 10, 20), options={"N1": 60})


def _run(root, **kw):
    cfg = _cfg()
    points = expand(cfg)
    store = StudyStore(root)
    store.begin_run(cfg, points, ["test"])
    return run_sweep(points, store, point_fn=fake_point, progress=False, **kw)


def _stable(df):
    return df.drop(columns=[c for c in VOLATILE if c in df])


def assert_same_table(a, b):
    pd.testing.assert_frame_equal(_stable(a), _stable(b), check_exact=True)


def test_local_pool_stores_every_point_and_failures_with_reasons(tmp_path):
    s = _run(tmp_path, workers=2)
    assert (s.planned, s.computed, s.skipped) == (15, 15, 0)
    assert (s.failed_now, s.failed_total) == (6, 6)
    assert "15 points, 0 already stored, 15 computed (6 failed)" in s.line()
    assert s.line().endswith("9 ok, 6 failed in total (3 error, 3 infeasible)")
    df = load_results(tmp_path)
    assert len(df) == 15 and df["key"].is_unique
    bad = df[df.theta_level_deg == 30]
    assert set(bad.status) == {"error"}
    assert set(bad.message) == {"RuntimeError: stand-in crash"}
    assert set(df[df.theta_level_deg == 20].message) == {"stand-in: torque bound"}
    # the stiff baseline is stored even where SPECTA failed, and it is the real one
    assert df[df.theta_level_deg != 30].stiff_energy_J.notna().all()
    assert df.loc[(df.theta_level_deg == 0) & (df.dtheta_deg == 0), "stiff_energy_J"].item() == 0
    ok = df[df.status == "optimal"]
    assert ok.gain_energy_J.round(9).equals((ok.stiff_energy_J - ok.specta_energy_J).round(9))
    assert len(list((tmp_path / "solutions").glob("*.json"))) == len(ok)
    assert set(load_plan(tmp_path).key) == set(df.key)


def test_resume_recomputes_nothing_and_retry_failed_only_failures(tmp_path):
    _run(tmp_path, workers=0)
    first = load_results(tmp_path)
    again = _run(tmp_path, workers=2)
    assert (again.computed, again.skipped, again.failed_total) == (0, 15, 6)
    retry = _run(tmp_path, workers=0, retry_failed=True)
    assert (retry.computed, retry.skipped, retry.failed_now) == (6, 9, 6)
    assert_same_table(load_results(tmp_path), first)


def test_dask_local_cluster_gives_the_same_table(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        s = _run(tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert (s.computed, s.failed_now) == (15, 6)
    _run(tmp_path / "local", workers=0)
    assert_same_table(load_results(tmp_path / "dask"), load_results(tmp_path / "local"))


RESUME_SCRIPT = """
import sys
sys.path.insert(0, {tests!r})
from test_study_runner import _run
s = _run({root!r}, workers=2)
print(s.computed, s.skipped, s.failed_total)
"""


def _records(root):
    return {p.name: p.read_bytes() for p in (root / "points").glob("*.json")}


def _sweep_process(root):
    import subprocess
    import sys

    code = RESUME_SCRIPT.format(tests=os.path.dirname(__file__), root=str(root))
    env = {**os.environ, "SPECTA_FAKE_SLEEP": "0.3"}
    return subprocess.Popen(
        [sys.executable, "-c", code], env=env, start_new_session=True, stdout=subprocess.PIPE
    )


def test_kill_9_mid_sweep_then_resume_equals_uninterrupted(tmp_path):
    import signal

    root = tmp_path / "killed"
    proc = _sweep_process(root)
    deadline = time.monotonic() + 120
    while not (root / "points").exists() or len(_records(root)) < 4:
        assert proc.poll() is None, "the sweep finished before it could be killed"
        assert time.monotonic() < deadline
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the driver, the forkserver and the workers
    proc.wait()
    before = _records(root)
    assert 4 <= len(before) < 15
    resumed = _sweep_process(root)
    out, _ = resumed.communicate(timeout=120)
    computed, skipped, failed = map(int, out.split())
    assert resumed.returncode == 0
    assert (computed, skipped, failed) == (15 - len(before), len(before), 6)
    after = _records(root)
    assert all(after[name] == data for name, data in before.items())  # nothing recomputed
    assert len(after) == 15 == len(set(load_results(root).key))  # nothing lost, no duplicate
    # a write cut by the kill leaves at most a hidden temporary file, never a partial record
    assert all(p.name.startswith(".") for p in root.glob("**/*.tmp"))
    _run(tmp_path / "straight", workers=0)
    assert_same_table(load_results(root), load_results(tmp_path / "straight"))


def test_time_budget_interrupts_python_level_work():
    from specta_mj.study.point import PointTimeoutError, _time_budget

    with pytest.raises(PointTimeoutError, match=r"^no result within 0.05 s \(--point-timeout\)$"):
        with _time_budget(0.05):
            time.sleep(30)
    with _time_budget(None):  # no budget: nothing armed
        time.sleep(0.01)

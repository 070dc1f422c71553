"""Run a sweep's points on a local process pool or a Dask distributed cluster.

The driver (this process) is the only writer of the study folder: workers return
:class:`~specta_mj.study.point.PointOutcome` objects and the driver stores each one as soon
as it arrives, so workers need no shared file system (a real cluster's workers only need
``specta_mj`` importable). Points already stored are skipped, which is the whole of resuming.

Local pools use the ``forkserver`` start method with the solver stack preloaded, so each
worker imports casadi once and then keeps its built solvers (see :mod:`.point`). A worker
whose driver has died (``kill -9``) exits by itself instead of finishing orphaned work.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field

from specta_mj.exceptions import ConfigError
from specta_mj.study.plan import PointSpec
from specta_mj.study.point import PointOutcome, base_record, run_point
from specta_mj.study.store import StudyStore, is_solved

PointFn = Callable[[PointSpec], PointOutcome]
POOL_RESTARTS = 3
"""How often a local pool whose worker died (segfault, OOM kill) is rebuilt."""


@dataclass(frozen=True, kw_only=True)
class SweepSummary:
    """What a sweep did."""

    planned: int
    """Points in the grid."""
    skipped: int
    """Already stored before this run (not recomputed)."""
    computed: int
    """Computed and stored by this run."""
    failed_now: int
    """Of ``computed``, the points that failed."""
    failed_total: int
    """Failed points stored in the folder for this grid."""
    elapsed_s: float
    """Wall time of this run [s]."""
    failures: dict = field(default_factory=dict)
    """Status -> count over the stored failed points of this grid."""

    def line(self) -> str:
        """One-line human summary."""
        per = self.elapsed_s / self.computed if self.computed else 0.0
        return (
            f"sweep: {self.planned} points, {self.skipped} already stored, {self.computed} "
            f"computed ({self.failed_now} failed) in {self.elapsed_s:.1f} s ({per:.2f} s/point); "
            f"{self.planned - self.failed_total} ok, {self.failed_total} failed in total"
            + (
                " (" + ", ".join(f"{n} {s}" for s, n in sorted(self.failures.items())) + ")"
                if self.failures
                else ""
            )
        )


def _watch_driver(driver_pid: int) -> None:
    """Exit this worker once the driver process is gone (workers are forkserver children)."""
    parent = os.getppid()

    def watch() -> None:
        while True:
            try:
                os.kill(driver_pid, 0)
            except ProcessLookupError:
                os._exit(1)
            if os.getppid() != parent:
                os._exit(1)
            time.sleep(0.5)

    threading.Thread(target=watch, daemon=True).start()


def _worker_init(driver_pid: int) -> None:
    _watch_driver(driver_pid)


def _failed(spec: PointSpec, reason: str) -> PointOutcome:
    rec = base_record(spec)
    rec.update(status="error", message=reason)
    return PointOutcome(key=spec.key, record=rec)


def _local(points: list[PointSpec], point_fn: PointFn, workers: int) -> Iterator[PointOutcome]:
    if workers == 0:  # in-process, for debugging
        for p in points:
            try:
                out = point_fn(p)
            except Exception as e:  # the point function itself raised
                out = _failed(p, f"{type(e).__name__}: {e}")
            yield out
        return
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(["specta_mj.study.point", "casadi", "numpy"])
    todo = {p.key: p for p in points}
    for _attempt in range(POOL_RESTARTS + 1):
        if not todo:
            return
        pool = ProcessPoolExecutor(
            workers, mp_context=ctx, initializer=_worker_init, initargs=(os.getpid(),)
        )
        futures = {pool.submit(point_fn, p): p for p in todo.values()}
        try:
            for fut in as_completed(futures):
                spec = futures[fut]
                try:
                    out = fut.result()
                except BrokenProcessPool:
                    break  # a worker died: rebuild the pool for what is left
                except Exception as e:  # the point function itself raised
                    out = _failed(spec, f"{type(e).__name__}: {e}")
                del todo[spec.key]
                yield out
        finally:
            pool.shutdown(wait=False, cancel_futures=True)
    for spec in todo.values():
        yield _failed(spec, "worker process died repeatedly on this point (crash or OOM)")


def _dask(points: list[PointSpec], point_fn: PointFn, address: str) -> Iterator[PointOutcome]:
    from distributed import Client
    from distributed import as_completed as dask_completed

    try:
        client = Client(address, timeout="20s")
    except (OSError, TimeoutError, ValueError) as e:
        raise ConfigError(
            "--scheduler", address, f"a reachable Dask scheduler, e.g. tcp://host:8786 ({e})"
        ) from None
    try:
        futures = {}
        for p in points:
            fut = client.submit(point_fn, p, key=f"specta-point-{p.key}", pure=False)
            futures[fut.key] = (fut, p)
        for fut in dask_completed([f for f, _ in futures.values()]):
            spec = futures[fut.key][1]
            try:
                out = fut.result()
            except Exception as e:  # the point function raised, or its worker was lost
                out = _failed(spec, f"{type(e).__name__}: {e}")
            fut.release()
            yield out
    finally:
        client.close()


def outcomes(
    points: list[PointSpec],
    point_fn: PointFn = run_point,
    workers: int | None = None,
    scheduler: str | None = None,
) -> Iterator[PointOutcome]:
    """Compute points and yield their outcomes as they finish (in completion order).

    Args:
        points: What to compute.
        point_fn: A picklable top-level function ``PointSpec -> PointOutcome``.
        workers: Local pool size (default: every core; 0 runs in this process).
        scheduler: Address of a Dask scheduler; when given, ``workers`` is ignored.
    """
    if scheduler:
        return _dask(points, point_fn, scheduler)
    if workers is None:
        workers = os.cpu_count() or 1
    if workers < 0:
        raise ConfigError("--workers", workers, "an integer >= 0 (0: run in this process)")
    return _local(points, point_fn, min(workers, max(len(points), 1)))


def run_sweep(
    points: list[PointSpec],
    store: StudyStore,
    *,
    point_fn: PointFn = run_point,
    workers: int | None = None,
    scheduler: str | None = None,
    retry_failed: bool = False,
    progress: bool = True,
    on_outcome: Callable[[PointOutcome], None] | None = None,
) -> SweepSummary:
    """Compute every point not yet stored, storing each one the moment it finishes.

    Args:
        points: The grid (:func:`specta_mj.study.plan.expand`).
        store: The study folder; :meth:`StudyStore.begin_run` must have been called.
        retry_failed: Recompute stored points whose status is a failure.
        progress: Show a tqdm bar (points done, failures, time left) on stderr.
        on_outcome: Called after each point is stored.
    """
    from tqdm import tqdm

    t0 = time.perf_counter()
    done = store.done()
    wanted = {p.key for p in points}
    keep = {k: s for k, s in done.items() if k in wanted and (is_solved(s) or not retry_failed)}
    todo = [p for p in points if p.key not in keep]
    failed_before = sum(1 for s in keep.values() if not is_solved(s))
    failed_now = 0
    bar = tqdm(
        total=len(points),
        initial=len(keep),
        unit="pt",
        smoothing=0.0,  # points differ 100x in cost: the mean rate gives the steadier ETA
        desc="sweep",
        disable=not progress,
        dynamic_ncols=True,
    )
    bar.set_postfix(failed=failed_before)
    computed = 0
    try:
        stream: Iterable[PointOutcome] = outcomes(todo, point_fn, workers, scheduler)
        for out in stream:
            store.put(out.key, out.record, out.solution)
            computed += 1
            if not is_solved(out.record.get("status")):
                failed_now += 1
            bar.update(1)
            bar.set_postfix(failed=failed_before + failed_now)
            if on_outcome is not None:
                on_outcome(out)
    finally:
        bar.close()
    failures: dict[str, int] = {}
    for key, status in store.done().items():
        if key in wanted and not is_solved(status):
            failures[status] = failures.get(status, 0) + 1
    return SweepSummary(
        planned=len(points),
        skipped=len(keep),
        computed=computed,
        failed_now=failed_now,
        failed_total=failed_before + failed_now,
        elapsed_s=time.perf_counter() - t0,
        failures=failures,
    )

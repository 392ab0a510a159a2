"""Executors of a sweep: local processes (``concurrent.futures``) or ``dask.distributed``.

Both yield ``(point index, result)`` in the order points finish; the result of a point whose
process or worker died is a ``failed`` record with the reason. No scheduling of our own: the
local pool and the Dask scheduler decide where and when each point runs.
"""
from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

__all__ = ["run_local", "run_dask", "DASK_MISSING"]

DASK_MISSING = ("--scheduler needs dask.distributed, which is not installed; install the extra: "
                "pip install -e \".[dask]\"")
#: times a point is tried again after its pool broke (a killed process takes its peers down)
POOL_RETRIES = 1


def _failed(reason: str) -> dict:
    return {"status": "failed", "error": reason, "steady": {}, "theory": {},
            "theory_errors": {}, "summary": None, "wall_time_s": float("nan")}


def run_local(tasks: dict, workers: int | None):
    """Run ``tasks`` ({index: task}) on a ``ProcessPoolExecutor`` of ``workers`` processes.

    A process killed from outside (out of memory, a signal) breaks the pool: the points that
    were still pending are then tried once more in a new pool, and a point that breaks it twice
    is recorded as failed.
    """
    from kinetics_sym.sweep.runner import run_point

    workers = workers or os.cpu_count() or 1
    attempts = {i: 0 for i in tasks}
    pending = dict(tasks)
    while pending:
        broken = []
        with ProcessPoolExecutor(max_workers=min(workers, len(pending))) as pool:
            futures = {pool.submit(run_point, task): i for i, task in pending.items()}
            for fut in as_completed(futures):
                i = futures[fut]
                try:
                    res = fut.result()
                except BrokenProcessPool:
                    broken.append(i)
                    continue
                except Exception as exc:   # e.g. a result that cannot be unpickled
                    res = _failed(f"{type(exc).__name__}: {exc}")
                pending.pop(i)
                yield i, res
        for i in broken:
            attempts[i] += 1
            if attempts[i] > POOL_RETRIES:
                pending.pop(i)
                yield i, _failed("BrokenProcessPool: the worker process died (killed or out "
                                 "of memory) while this point was running or queued")


def run_dask(tasks: dict, workers: int | None, scheduler: str):
    """Run ``tasks`` on dask.distributed: a new ``LocalCluster`` (``scheduler="local"``) or
    the scheduler at the address ``scheduler`` (``tcp://host:8786``).

    Each point is one ``client.submit(run_point, task, pure=False)``; results come back through
    the scheduler as they finish (``as_completed``). A worker that dies is handled by Dask
    (the task is moved to another worker, up to ``distributed.scheduler.allowed-failures``
    times); a point that still fails is recorded as failed.
    """
    try:
        import dask
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise ValueError(DASK_MISSING) from None
    from kinetics_sym.sweep.runner import run_point

    cluster = None
    # DSMC replicas run in a process pool inside the point: worker processes may not be daemons
    with dask.config.set({"distributed.worker.daemon": False}):
        if scheduler == "local":
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1,
                                   threads_per_worker=1, processes=True,
                                   dashboard_address=None)
            client = Client(cluster)
        else:
            try:
                client = Client(scheduler, timeout="30s")
            except OSError as exc:
                raise ValueError(f"--scheduler={scheduler!r}: cannot connect ({exc}); allowed: "
                                 "'local' or the address of a running dask scheduler "
                                 "(tcp://host:8786)") from None
    try:
        futures = {client.submit(run_point, task, pure=False, key=f"sweep-point-{i}-"
                                 f"{os.path.basename(task['dir'])}"): i
                   for i, task in tasks.items()}
        for fut in dask_completed(futures):
            i = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:   # KilledWorker, lost connection, ...
                res = _failed(f"{type(exc).__name__}: {exc}")
            yield i, res
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

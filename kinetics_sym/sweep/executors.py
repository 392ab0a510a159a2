"""Executors of a sweep: local processes (``concurrent.futures``) or ``dask.distributed``.

Both yield ``(point index, result)`` in the order points finish; the result of a point whose
process or worker died is a ``failed`` record with the reason. No scheduling of our own: the
local pool and the Dask scheduler decide where and when each point runs.
"""
from __future__ import annotations

import logging
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

from kinetics_sym.sweep import point

__all__ = ["run_local", "run_dask", "DASK_MISSING"]

DASK_MISSING = ("--scheduler needs dask.distributed, which is not installed; install the extra: "
                "pip install -e \".[dask]\"")


def run_local(tasks: dict, workers: int | None):
    """Run ``tasks`` ({index: task}) on a ``ProcessPoolExecutor`` of ``workers`` processes.

    A process killed from outside (out of memory, a signal) breaks the whole pool, so the
    points that had not finished are then run once more, each in a pool of its own
    (``workers`` at a time): a point that kills its process again is recorded as failed, and
    the others finish normally.
    """
    workers = workers or os.cpu_count() or 1
    broken = []
    with ProcessPoolExecutor(max_workers=min(workers, len(tasks))) as pool:
        futures = {pool.submit(point.run_point, task): i for i, task in tasks.items()}
        for fut in as_completed(futures):
            try:
                yield futures[fut], fut.result()
            except BrokenProcessPool:
                broken.append(futures[fut])
            except Exception as exc:   # e.g. a result that cannot be unpickled
                yield futures[fut], point.failed_result(f"{type(exc).__name__}: {exc}")
    broken.sort()
    for start in range(0, len(broken), workers):
        yield from _isolated({i: tasks[i] for i in broken[start:start + workers]})


def _isolated(tasks: dict):
    """Run each task in a one-process pool of its own (after a pool broke)."""
    pools = {i: ProcessPoolExecutor(max_workers=1) for i in tasks}
    try:
        futures = {pools[i].submit(point.run_point, task): i for i, task in tasks.items()}
        for fut in as_completed(futures):
            try:
                res = fut.result()
            except BrokenProcessPool:
                res = point.failed_result("BrokenProcessPool: the process running this point died "
                              "(killed or out of memory), twice")
            except Exception as exc:
                res = point.failed_result(f"{type(exc).__name__}: {exc}")
            yield futures[fut], res
    finally:
        for pool in pools.values():
            pool.shutdown(wait=True)


def run_dask(tasks: dict, workers: int | None, scheduler: str):
    """Run ``tasks`` on dask.distributed: a new ``LocalCluster`` (``scheduler="local"``) or
    the scheduler at the address ``scheduler`` (``tcp://host:8786``).

    Each point is one ``client.submit(point.run_point, task, pure=False)``; results come
    back through the scheduler as they finish (``as_completed``). A worker that dies is
    handled by Dask (the task moves to another worker, up to
    ``distributed.scheduler.allowed-failures`` times); a point that still fails is recorded.
    """
    try:
        import dask
        from dask.distributed import Client, LocalCluster
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise ValueError(DASK_MISSING) from None
    cluster = None
    # DSMC replicas run in a process pool inside the point: worker processes may not be daemons
    with dask.config.set({"distributed.worker.daemon": False}):
        if scheduler == "local":
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1,
                                   threads_per_worker=1, processes=True,
                                   dashboard_address=None,
                                   silence_logs=logging.CRITICAL)   # shutdown chatter
            client = Client(cluster)
        else:
            try:
                client = Client(scheduler, timeout="30s")
            except OSError as exc:
                raise ValueError(f"--scheduler={scheduler!r}: cannot connect ({exc}); allowed: "
                                 "'local' or the address of a running dask scheduler "
                                 "(tcp://host:8786)") from None
    try:
        futures = {client.submit(point.run_point, task, pure=False, key=f"sweep-point-{i}-"
                                 f"{os.path.basename(task['dir'])}"): i
                   for i, task in tasks.items()}
        for fut in dask_completed(futures):
            i = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:   # KilledWorker, lost connection, ...
                res = point.failed_result(f"{type(exc).__name__}: {exc}")
            yield i, res
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

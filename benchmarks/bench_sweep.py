"""Sweep scaling benchmark (not a test): local workers' speed-up and the Dask overhead per point.

Run ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_sweep.py [--quick] [--repeats 3]``; prints
Markdown tables for docs/benchmarks.md.

1. Speed-up: a 16-point HD sweep (alpha x beta = 4 x 4, N = 2e4, one replica, s = 20 collisions
   per particle, free cooling) run one point after the other in this process (the baseline),
   then with 1, 2 and 4 local worker processes (``concurrent.futures``). Each configuration is
   repeated and the median wall time taken; repetitions are interleaved (baseline, 1, 2, 4,
   baseline, ...) so that every ratio is measured under the same machine load.
2. Dask overhead: the same 16 points made trivial (N = 200, s = 1) run with 2 local workers and
   on a dask LocalCluster of 2 workers. The cluster's start-up and shut-down are timed apart;
   overhead per point = (Dask wall - start-up - local wall) / 16.

The 1-minute load average is printed with each table (the machine may be shared).
"""
from __future__ import annotations

import argparse
import copy
import os
import platform
import statistics
import tempfile
import time

from kinetics_sym.sweep import parse_sweep, run_sweep

__all__ = ["sixteen_points", "time_sweep", "main"]


def sixteen_points(N: int = 20000, s: float = 20.0) -> dict:
    """The benchmark sweep: HD, alpha in {0.6, 0.7, 0.8, 0.9} x beta in {-0.2, 0, 0.3, 0.6}."""
    return {"sweep": {"name": "bench16", "seed": 1, "replicas": 1},
            "scene": {"particles": {"dims": "HD", "kappa": 0.5},
                      "initial": {"type": "maxwellian", "T": 1.0,
                                  "theta": {"evaluate": "theta_hcs", "approx": "ma"}},
                      "run": {"N": N, "collisions_per_particle": s},
                      "observables": {"record": ["T", "theta", "a20", "a02", "a11"],
                                      "every": s / 10, "steady_from": s / 2}},
            "axes": [{"key": "collisions.alpha", "values": [0.6, 0.7, 0.8, 0.9]},
                     {"key": "collisions.beta", "values": [-0.2, 0.0, 0.3, 0.6]}],
            "theory": [{"quantity": "theta_hcs", "approx": "ma"}]}


def time_sweep(raw: dict, **kwargs) -> float:
    """Wall seconds of one fresh run of the sweep (new output directory, no figures)."""
    sweep = parse_sweep(copy.deepcopy(raw))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = run_sweep(sweep, tmp, quiet=True, figures=False, **kwargs)
        wall = time.perf_counter() - t0
    if res["failed"]:
        raise RuntimeError(f"{res['failed']} benchmark points failed")
    return wall


def _load() -> str:
    return f"{os.getloadavg()[0]:.1f}"


def bench_speedup(repeats: int, raw: dict) -> list[dict]:
    configs = [("one process (serial, no pool)", {"serial": True})] + [
        (f"{w} local worker{'s' if w > 1 else ''}", {"workers": w}) for w in (1, 2, 4)]
    times = {name: [] for name, _ in configs}
    for _ in range(repeats):
        for name, kw in configs:
            times[name].append(time_sweep(raw, **kw))
    base = statistics.median(times[configs[0][0]])
    return [{"config": name, "median_s": statistics.median(t), "runs": t,
             "speedup": base / statistics.median(t)} for name, t in times.items()]


def bench_dask(repeats: int, raw: dict, workers: int = 2) -> dict | None:
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        return None
    starts, local, dask = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
        client.close()
        cluster.close()
        starts.append(time.perf_counter() - t0)
        local.append(time_sweep(raw, workers=workers))
        dask.append(time_sweep(raw, workers=workers, scheduler="local"))
    n = 16
    s, lo, da = (statistics.median(x) for x in (starts, local, dask))
    return {"startup_s": s, "local_s": lo, "dask_s": da, "per_point_local_ms": 1e3 * lo / n,
            "per_point_dask_ms": 1e3 * (da - s) / n, "overhead_ms": 1e3 * (da - s - lo) / n}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller points, one repeat")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    repeats = 1 if args.quick else args.repeats
    raw = sixteen_points(N=4000, s=5.0) if args.quick else sixteen_points()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}; load average before: {_load()}")
    rows = bench_speedup(repeats, raw)
    print(f"\n16-point sweep (N = {raw['scene']['run']['N']}, s = "
          f"{raw['scene']['run']['collisions_per_particle']:g}, 1 replica), median of {repeats}"
          f"; load average after: {_load()}\n")
    print("| configuration | wall time (s) | speed-up vs one process |")
    print("|---|---:|---:|")
    for r in rows:
        print(f"| {r['config']} | {r['median_s']:.2f} | {r['speedup']:.2f} |")
    d = bench_dask(repeats, sixteen_points(N=200, s=1.0))
    if d is None:
        print("\n(dask.distributed not installed: no Dask overhead measured)")
        return 0
    print(f"\nDask overhead: 16 trivial points (N = 200, s = 1), 2 workers, median of {repeats}; "
          f"load average after: {_load()}\n")
    print("| | value |")
    print("|---|---:|")
    print(f"| LocalCluster start + stop (s) | {d['startup_s']:.2f} |")
    print(f"| local processes: sweep wall (s) | {d['local_s']:.2f} |")
    print(f"| Dask LocalCluster: sweep wall incl. start-up (s) | {d['dask_s']:.2f} |")
    print(f"| per point, local processes (ms) | {d['per_point_local_ms']:.0f} |")
    print(f"| per point, Dask without start-up (ms) | {d['per_point_dask_ms']:.0f} |")
    print(f"| Dask overhead per point vs local (ms) | {d['overhead_ms']:.0f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

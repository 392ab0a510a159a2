"""Sweep scaling benchmark (not a test): local workers' speed-up and the Dask overhead per point.

Run ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_sweep.py [--quick] [--repeats 3]``; prints
Markdown tables for docs/benchmarks.md.

1. Speed-up: a 16-point HD sweep (alpha x beta = 4 x 4, N = 2e4, one replica, s = 20 collisions
   per particle, free cooling) run one point after the other in this process (the baseline),
   then with 1, 2 and 4 local worker processes (``concurrent.futures``). Each configuration is
   repeated and the median wall time taken; repetitions are interleaved (baseline, 1, 2, 4,
   baseline, ...) so that every ratio is measured under the same machine load.
2. Dask overhead: the same grid made trivial (N = 200, s = 1; 16 and 64 points) run with 2
   local workers and on a dask LocalCluster of 2 workers. The cost per point of each executor is
   the slope (wall(64) - wall(16)) / 48, so the fixed start-up drops out; the overhead per point
   is the difference of the slopes, and the fixed extra cost of Dask the difference of the
   intercepts.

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


def sixteen_points(N: int = 20000, s: float = 20.0, side: int = 4) -> dict:
    """The benchmark sweep: HD, alpha in [0.6, 0.9] x beta in [-0.2, 0.6], ``side`` values each
    (4 x 4 = 16 points by default)."""
    return {"sweep": {"name": "bench16", "seed": 1, "replicas": 1},
            "scene": {"particles": {"dims": "HD", "kappa": 0.5},
                      "initial": {"type": "maxwellian", "T": 1.0,
                                  "theta": {"evaluate": "theta_hcs", "approx": "ma"}},
                      "run": {"N": N, "collisions_per_particle": s},
                      "observables": {"record": ["T", "theta", "a20", "a02", "a11"],
                                      "every": s / 10, "steady_from": s / 2}},
            "axes": [{"key": "collisions.alpha", "linspace": [0.6, 0.9, side]},
                     {"key": "collisions.beta", "linspace": [-0.2, 0.6, side]}],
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


def bench_dask(repeats: int, workers: int = 2) -> dict | None:
    """Per-point cost of trivial points, local processes vs a LocalCluster, from the slope
    between a 16-point and a 64-point sweep (so that the start-up of either drops out)."""
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        return None
    small, large = sixteen_points(N=200, s=1.0), sixteen_points(N=200, s=1.0, side=8)
    walls = {(ex, n): [] for ex in ("local", "dask") for n in (16, 64)}
    for _ in range(repeats):
        for n, raw in ((16, small), (64, large)):
            walls[("local", n)].append(time_sweep(raw, workers=workers))
            walls[("dask", n)].append(time_sweep(raw, workers=workers, scheduler="local"))
    med = {k: statistics.median(v) for k, v in walls.items()}
    slope = {ex: (med[(ex, 64)] - med[(ex, 16)]) / 48 for ex in ("local", "dask")}
    return {"walls": med, "per_point_local_ms": 1e3 * slope["local"],
            "per_point_dask_ms": 1e3 * slope["dask"],
            "overhead_ms": 1e3 * (slope["dask"] - slope["local"]),
            "startup_s": med[("dask", 16)] - 16 * slope["dask"]
            - (med[("local", 16)] - 16 * slope["local"])}


def _print_speedup(rows, raw, repeats) -> None:
    print(f"\n16-point sweep (N = {raw['scene']['run']['N']}, s = "
          f"{raw['scene']['run']['collisions_per_particle']:g}, 1 replica), median of {repeats}"
          f"; load average after: {_load()}\n")
    print("| configuration | wall time (s) | speed-up vs one process | runs (s) |")
    print("|---|---:|---:|---|")
    for r in rows:
        runs = ", ".join(f"{t:.1f}" for t in r["runs"])
        print(f"| {r['config']} | {r['median_s']:.2f} | {r['speedup']:.2f} | {runs} |")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller points, one repeat")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--dask-only", action="store_true", help="only the Dask overhead")
    args = parser.parse_args(argv)
    repeats = 1 if args.quick else args.repeats
    raw = sixteen_points(N=4000, s=5.0) if args.quick else sixteen_points()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}; load average before: {_load()}")
    rows = [] if args.dask_only else bench_speedup(repeats, raw)
    if rows:
        _print_speedup(rows, raw, repeats)
    d = bench_dask(repeats)
    if d is None:
        print("\n(dask.distributed not installed: no Dask overhead measured)")
        return 0
    w = d["walls"]
    print(f"\nDask overhead: trivial points (N = 200, s = 1), 2 workers, median of {repeats}; "
          f"load average after: {_load()}\n")
    print("| | local processes | Dask LocalCluster |")
    print("|---|---:|---:|")
    print(f"| 16 points: sweep wall (s) | {w[('local', 16)]:.2f} | {w[('dask', 16)]:.2f} |")
    print(f"| 64 points: sweep wall (s) | {w[('local', 64)]:.2f} | {w[('dask', 64)]:.2f} |")
    print(f"| per point (slope 16 -> 64, ms) | {d['per_point_local_ms']:.0f} | "
          f"{d['per_point_dask_ms']:.0f} |")
    print(f"\nDask overhead per point vs local: {d['overhead_ms']:.0f} ms; extra fixed cost "
          f"(cluster start-up and shut-down): {d['startup_s']:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

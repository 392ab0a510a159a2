"""DSMC performance benchmark (not a test): collisions/s, speed-up vs a per-pair loop, memory.

Run ``python benchmarks/bench_dsmc.py [--quick]``; prints a Markdown table for docs/benchmarks.md.
All figures are medians over several repetitions, at the default per-step collision probability
of the scene (run.collision_prob = 0.02), free cooling, N = 1e5, one core.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
import tracemalloc

import numpy as np

from kinetics_sym.dsmc import parse_scene
from kinetics_sym.dsmc.collisions import CollisionModel, ParticleState, collide_pairs_loop
from kinetics_sym.dsmc.engine import Branch
from kinetics_sym.dsmc.protocols import phases_for

__all__ = ["bench_engine", "bench_loop", "measure_memory", "main"]


def _scene(dims, beta, record, n, cpp, every=0.5):
    return parse_scene({"particles": {"dims": dims, "kappa": 0.4},
                        "collisions": {"alpha": 0.9, "beta": beta},
                        "run": {"N": n, "collisions_per_particle": cpp, "seed": 1},
                        "observables": {"record": list(record), "every": every}})


def bench_engine(dims, beta, record=("T",), n=100000, cpp=4.0, reps=3, every=0.5) -> float:
    """Median accepted collisions per second of a full engine run (records and rescaling)."""
    rates = []
    for r in range(reps):
        sc = _scene(dims, beta, record, n, cpp, every)
        br = Branch(sc, np.random.default_rng(r), phases_for(sc))
        t0 = time.perf_counter()
        br.run()
        rates.append(br.n_acc_total / (time.perf_counter() - t0))
    return statistics.median(rates)


def bench_loop(dims, beta, n=100000, steps=3, reps=3) -> float:
    """Median accepted collisions per second of the plain per-pair Python loop (same algorithm)."""
    d_t, d_r = (2, 1) if dims == "HD" else (3, 3)
    rates = []
    for r in range(reps):
        rng = np.random.default_rng(r)
        v = rng.standard_normal((d_t, n))
        w = None if beta == -1 else rng.standard_normal((d_r, n))
        st = ParticleState(v, w)
        model = CollisionModel(d_t, d_r, 0.9, beta, 0.4)
        m = int(0.5 * 0.02 * n / 0.11)
        t0 = time.perf_counter()
        acc = sum(collide_pairs_loop(model, st, rng, m)[0] for _ in range(steps))
        rates.append(acc / (time.perf_counter() - t0))
    return statistics.median(rates)


def measure_memory(dims, beta, record, n=100000) -> float:
    """Peak traced bytes per particle of a short run (state + step + record temporaries)."""
    tracemalloc.start()
    sc = _scene(dims, beta, record, n, 1.0)
    br = Branch(sc, np.random.default_rng(0), phases_for(sc))
    br.run()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / n


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = ap.parse_args(argv)
    reps = 2 if args.quick else 5
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, NumPy {np.__version__}, "
          f"load average {os.getloadavg()[0]:.2f}")
    print("\n| case (N = 1e5, free cooling, alpha = 0.9) | accepted collisions/s |")
    print("|---|---|")
    rows = {}
    for dims in ("HD", "HS"):
        for beta, lab in ((0.0, "rough"), (-1.0, "smooth")):
            rec = ("T", "theta", "a20") if beta == 0.0 else ("T", "a20")
            rows[(dims, lab)] = bench_engine(dims, beta, rec, reps=reps)
            print(f"| {dims} {lab}, records {', '.join(rec)} | {rows[(dims, lab)]:.3g} |")
        rec = ("T", "theta", "a20", "hist_c", "hist_w", "hist_cw")
        h = bench_engine(dims, 0.0, rec, reps=reps, every=0.05)
        h0 = bench_engine(dims, 0.0, ("T", "theta", "a20"), reps=reps, every=0.05)
        print(f"| {dims} rough, records every 0.05 without / with histograms | "
              f"{h0:.3g} / {h:.3g} |")
    print("\n| per-pair Python loop vs vectorised (rough) | loop collisions/s | speed-up |")
    print("|---|---|---|")
    for dims in ("HD", "HS"):
        lp = bench_loop(dims, 0.0, reps=max(1, reps // 2))
        print(f"| {dims} | {lp:.3g} | {rows[(dims, 'rough')] / lp:.0f}x |")
    print("\n| memory (peak traced bytes per particle, rough, all scalar observables) | |")
    print("|---|---|")
    for dims in ("HD", "HS"):
        rec = ("T", "theta", "spin", "X", "a20", "a02", "a11") + (("a00_1",) if dims == "HS"
                                                                  else ())
        print(f"| {dims} | {measure_memory(dims, 0.0, rec):.0f} |")


if __name__ == "__main__":
    main()

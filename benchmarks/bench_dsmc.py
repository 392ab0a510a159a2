"""DSMC performance benchmark (not a test): collisions/s, speed-up vs a per-pair loop, memory.

Run ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_dsmc.py [--quick]``; prints Markdown tables
for docs/benchmarks.md. Setup: free cooling, alpha = 0.9, kappa = 0.4, N = 1e5, one process (one
core), at the scene defaults (``run.batch_prob`` batches in free cooling). Every
figure is a median over repetitions; each repetition runs the engine and then the plain per-pair
Python loop of the same algorithm (:func:`kinetics_sym.dsmc.collisions_loop.collide_pairs_loop`) on
the engine's final state, so that the speed-up is a ratio measured under the same machine load.
The 1-minute load average is printed next to each row (the machine may be shared).
"""
from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import time
import tracemalloc

import numpy as np

from kinetics_sym.dsmc import parse_scene
from kinetics_sym.dsmc.collisions import CollisionModel, ParticleState, collide_step
from kinetics_sym.dsmc.collisions_loop import collide_pairs_loop
from kinetics_sym.dsmc.engine import Branch
from kinetics_sym.dsmc.protocols import phases_for

__all__ = ["bench_case", "bench_driven", "loop_rate", "main", "measure_memory"]

#: driven cases of :func:`bench_driven`: (label, driving table, beta)
DRIVEN_CASES = (
    ("free cooling, rough", {"type": "none"}, 0.0),
    ("free cooling, smooth", {"type": "none"}, -1.0),
    ("splitting eps = 0.5, rough", {"type": "splitting", "T_wn": 1.0, "eps": 0.5}, 0.0),
    ("Langevin xi0 = 0.445, smooth", {"type": "langevin", "xi0": 0.445}, -1.0),
    ("Langevin xi0 = 0.445, rough, rotational bath",
     {"type": "langevin", "xi0": 0.445, "rotational_bath": True}, 0.0),
)


def _scene(dims, beta, record, n, cpp, every=0.5, driving=None, kappa=0.4):
    return parse_scene({"particles": {"dims": dims, "kappa": kappa},
                        "collisions": {"alpha": 0.9, "beta": beta},
                        "driving": driving or {"type": "none"},
                        "run": {"N": n, "collisions_per_particle": cpp, "seed": 1},
                        "observables": {"record": list(record), "every": every}})


def bench_driven(dims, reps=5, n=100000, cpp=4.0) -> dict:
    """Accepted collisions per wall second of free cooling and driven scenes, interleaved.

    Each repetition runs every case of :data:`DRIVEN_CASES` once (uniform particles, kappa =
    1/2 for HD and 2/5 for HS, alpha = 0.9, records of T every 0.5 in s, default ``dt_drive``),
    so the driven/free ratios of one repetition are measured under the same load; the medians
    of the rates and of the per-repetition ratios are returned.
    """
    rates = {lab: [] for lab, _, _ in DRIVEN_CASES}
    ratios = {lab: [] for lab, _, _ in DRIVEN_CASES}
    loads = []
    for r in range(reps):
        got = {}
        for lab, drv, beta in DRIVEN_CASES:
            sc = _scene(dims, beta, ("T",), n, cpp, driving=drv,
                        kappa=0.5 if dims == "HD" else 0.4)
            br = Branch(sc, np.random.default_rng(r), phases_for(sc))
            t0 = time.perf_counter()
            br.run()
            got[lab] = br.n_acc_total / (time.perf_counter() - t0)
            rates[lab].append(got[lab])
        for lab, _, beta in DRIVEN_CASES:
            base = got["free cooling, smooth" if beta == -1.0 else "free cooling, rough"]
            ratios[lab].append(got[lab] / base)
        loads.append(os.getloadavg()[0])
    return {lab: (statistics.median(rates[lab]), statistics.median(ratios[lab]))
            for lab in rates} | {"load": statistics.median(loads)}


def loop_rate(br: Branch, steps: int = 2) -> tuple[float, float, float]:
    """(loop per wall s, loop per CPU s, kernel per CPU s) on copies of the branch's final state.

    Batches have the engine's size (the scene's ``batch_prob`` and the measured acceptance
    ratio). The loop and the bare vectorised kernel (:func:`collide_step` without records,
    rescaling or checkpoints) run the same algorithm on the same state, so their ratio compares
    like with like; the engine's full-run rate is the more conservative numerator.
    """
    sc, st = br.scene, br.state
    model = CollisionModel(sc.d_t, sc.d_r, sc.alpha, sc.beta, sc.kappa)
    m = math.ceil(0.5 * sc.batch_prob * sc.N / (br.n_acc_total / br.n_cand))

    def fresh():
        return ParticleState(st.v.copy(), None if st.w is None else st.w.copy())

    state, rng = fresh(), np.random.default_rng(12345)
    t0, c0 = time.perf_counter(), time.process_time()
    acc = sum(collide_pairs_loop(model, state, rng, m)[0] for _ in range(steps))
    loop_wall, loop_cpu = acc / (time.perf_counter() - t0), acc / (time.process_time() - c0)
    state, rng = fresh(), np.random.default_rng(12345)
    c0 = time.process_time()
    acc = sum(collide_step(model, state, rng, m, flush=False)[0] for _ in range(40 * steps))
    acc += collide_step(model, state, rng, 0, flush=True)[0]
    return loop_wall, loop_cpu, acc / (time.process_time() - c0)


def bench_case(dims, beta, record, n=100000, cpp=4.0, reps=5, every=0.5, loop=False) -> dict:
    """Median engine rate (full run with records and rescaling) and, optionally, loop ratio."""
    rates, cpu, ratios, cpu_ratios, loops, loads, accr, viol = [], [], [], [], [], [], [], 0
    kratios = []
    for r in range(reps):
        sc = _scene(dims, beta, record, n, cpp, every)
        br = Branch(sc, np.random.default_rng(r), phases_for(sc))
        loads.append(os.getloadavg()[0])
        t0, c0 = time.perf_counter(), time.process_time()
        br.run()
        rate = br.n_acc_total / (time.perf_counter() - t0)
        rate_cpu = br.n_acc_total / (time.process_time() - c0)
        rates.append(rate)
        cpu.append(rate_cpu)
        accr.append(br.n_acc_total / br.n_cand)
        viol += br.violations
        if loop:
            lp, lp_cpu, kern = loop_rate(br)
            loops.append(lp)
            ratios.append(rate / lp)
            cpu_ratios.append(rate_cpu / lp_cpu)
            kratios.append(kern / lp_cpu)
        loads.append(os.getloadavg()[0])
    out = {"rate": statistics.median(rates), "min": min(rates), "max": max(rates),
           "cpu": statistics.median(cpu),
           "load": statistics.median(loads), "acc": statistics.median(accr), "viol": viol}
    if loop:
        out.update(loop=statistics.median(loops), ratio=statistics.median(ratios),
                   cpu_ratio=statistics.median(cpu_ratios),
                   kernel_ratio=statistics.median(kratios))
    return out


def measure_memory(dims, beta, record, n=100000) -> tuple[float, float]:
    """(state bytes per particle, peak traced bytes per particle of a short run)."""
    tracemalloc.start()
    sc = _scene(dims, beta, record, n, 1.0)
    br = Branch(sc, np.random.default_rng(0), phases_for(sc))
    br.run()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return br.state.nbytes() / n, peak / n


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    ap.add_argument("--driven", action="store_true",
                    help="only the driven-scene throughput table")
    args = ap.parse_args(argv)
    reps = 3 if args.quick else 7
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, NumPy {np.__version__}, "
          f"load average at start {os.getloadavg()[0]:.2f}")
    print("\n| case (N = 1e5, alpha = 0.9, default dt_drive) | HD collisions/s | HD / free "
          "cooling | HS collisions/s | HS / free cooling |")
    print("|---|---|---|---|---|")
    res = {d: bench_driven(d, reps=max(3, reps - 2)) for d in ("HD", "HS")}
    for lab, _, beta in DRIVEN_CASES:
        print(f"| {lab} | " + " | ".join(f"{res[d][lab][0]:.3g} | {res[d][lab][1]:.2f}x"
                                         for d in ("HD", "HS")) + " |")
    print(f"(ratios: median over repetitions of driven/free cooling of the same particles, "
          f"rough or smooth, in the same repetition; load {res['HD']['load']:.1f} / "
          f"{res['HS']['load']:.1f})", flush=True)
    if args.driven:
        return
    print("\n| case (N = 1e5, free cooling, alpha = 0.9) | accepted collisions per wall s, "
          "median (min-max) | per CPU s | per-pair loop (wall) | engine / loop, wall (CPU) | "
          "kernel / loop (CPU) | acceptance | violations | load |")
    print("|---|---|---|---|---|---|---|---|---|")
    for dims in ("HD", "HS"):
        for beta, lab in ((0.0, "rough"), (-1.0, "smooth")):
            rec = ("T", "theta", "a20") if beta == 0.0 else ("T", "a20")
            res = bench_case(dims, beta, rec, reps=reps, loop=beta == 0.0)
            lp = (f"{res['loop']:.3g} | {res['ratio']:.0f}x ({res['cpu_ratio']:.0f}x) | "
                  f"{res['kernel_ratio']:.0f}x" if "loop" in res else "- | - | -")
            print(f"| {dims} {lab}, records {', '.join(rec)} | {res['rate']:.3g} "
                  f"({res['min']:.2g}-{res['max']:.2g}) | {res['cpu']:.3g} | {lp} | "
                  f"{res['acc']:.3f} | {res['viol']} | {res['load']:.1f} |", flush=True)
        rec = ("T", "theta", "a20")
        h0 = bench_case(dims, 0.0, rec, reps=reps, every=0.05)
        h = bench_case(dims, 0.0, rec + ("hist_c", "hist_w", "hist_cw"), reps=reps, every=0.05)
        print(f"| {dims} rough, records every 0.05 in s, without / with the three histograms | "
              f"{h0['rate']:.3g} / {h['rate']:.3g} | {h0['cpu']:.3g} / {h['cpu']:.3g} | - | - | "
              f"- | - | - | {h['load']:.1f} |", flush=True)
    print("\n| memory per particle (rough, all scalar observables) | state arrays | peak traced "
          "(state + step + record temporaries) |")
    print("|---|---|---|")
    for dims in ("HD", "HS"):
        rec = ("T", "theta", "spin", "X", "a20", "a02", "a11") + (("a00_1",) if dims == "HS"
                                                                  else ())
        state_b, peak_b = measure_memory(dims, 0.0, rec)
        print(f"| {dims} | {state_b:.0f} B | {peak_b:.0f} B |")


if __name__ == "__main__":
    main()

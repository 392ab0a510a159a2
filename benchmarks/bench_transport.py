"""Transport-coefficient evaluation benchmark (not a test): one 201 x 201 (alpha, beta) grid call.

Run ``python benchmarks/bench_transport.py [--repeats 7] [--n 201]``; prints a Markdown table
for the "Transport coefficients (MA)" section of docs/benchmarks.md: the median wall time of one
``evaluate(name, dims, alpha=grid, beta=grid, kappa)`` call per coefficient (theta_HCS included,
beta in [-0.99, 1] so that every point has an HCS), and, as the baseline measured in the same
run, one ``theta_hcs`` grid call alone.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

from kinetics_sym import numeric
from kinetics_sym.numeric.transport import COEFFICIENTS, RATES

__all__ = ["main"]

KAPPA = {"HD": 0.5, "HS": 0.4}


def _median(func, repeats):
    func()   # warm-up (imports the generated module)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--n", type=int, default=201)
    args = parser.parse_args(argv)
    a = np.linspace(0.0, 1.0, args.n)[:, None]
    b = np.linspace(-0.99, 1.0, args.n)[None, :]
    print(f"{platform.machine()}, {os.cpu_count()} CPUs, numpy {np.__version__}; grid "
          f"{args.n} x {args.n}, median of {args.repeats}")
    print("| quantity | HD (ms) | HS (ms) |\n|---|---|---|")
    rows = [("theta_hcs (baseline)", lambda d: numeric.theta_hcs(d, alpha=a, beta=b,
                                                                 kappa=KAPPA[d]))]
    for name in COEFFICIENTS + RATES:
        rows.append((name, lambda d, n=name: numeric.evaluate(n, d, alpha=a, beta=b,
                                                              kappa=KAPPA[d])))
    for label, call in rows:
        cells = [f"{1e3 * _median(lambda c=call, d=d: c(d), args.repeats):.1f}"
                 for d in ("HD", "HS")]
        print(f"| {label} | {' | '.join(cells)} |")


if __name__ == "__main__":
    main()

"""The accuracy/cost study as a benchmark: run it (optional) and summarise its table in Markdown.

    python benchmarks/bench_accuracy.py --run          # nice -n 10 recommended; ~1e8 collisions
    python benchmarks/bench_accuracy.py                # summary of tables/accuracy_cost.csv

The run is ``kinetics-sym accuracy --study`` (:func:`kinetics_sym.accuracy.study.run_study`,
working directory ``runs/accuracy``, resumable); it writes ``tables/accuracy_cost.csv``,
``docs/figures/accuracy_cost.png`` and ``runs/accuracy/machine.json`` (date, platform, load;
``machine_<families>.json`` for a run of some families, ``--family``).
The summary printed here (per quantity: each route's median wall time and error over the
points, and whether it is on the Pareto front) is the one quoted in ``docs/accuracy.md``.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from kinetics_sym.accuracy.pareto import PLOT_ERROR, route_summary  # noqa: E402


def summary_markdown(df) -> str:
    """One Markdown table per quantity: route, points, median wall time, median error, front."""
    out = []
    for q in PLOT_ERROR:
        summ = route_summary(df, q)
        if not len(summ):
            continue
        kind = "relative" if PLOT_ERROR[q] == "rel_err" else "absolute"
        out += [f"**{q}** (median {kind} error over the points)", "",
                "| route | points | wall time [s] | error | Pareto |", "|---|---:|---:|---:|:-:|"]
        out += [f"| {r.route} | {r.points} | {r.wall_time_s:.2g} | {r.error:.2g} | "
                f"{'*' if r.pareto else ''} |" for r in summ.itertuples()]
        out.append("")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="run the full study first")
    ap.add_argument("--table", default=str(ROOT / "tables" / "accuracy_cost.csv"))
    ap.add_argument("--out", default=str(ROOT / "runs" / "accuracy"))
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    import pandas as pd

    if args.run:
        from kinetics_sym.accuracy.study import run_study

        run_study(args.out, table=args.table,
                  figure=ROOT / "docs" / "figures" / "accuracy_cost.png", workers=args.workers,
                  quiet=False)
    for machine in sorted(Path(args.out).glob("machine*.json")):   # the full study, the parts
        print(f"{machine.name}: {json.dumps(json.loads(machine.read_text()))}")
    print(summary_markdown(pd.read_csv(args.table)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

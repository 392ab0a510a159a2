"""Benchmark of the symbolic pipeline (issue 2 item 7): cold regeneration and warm tables.

* cold: ``python derivations/all.py`` in a subprocess with a fresh, empty
  ``KINETICS_SYM_CACHE_DIR`` (every derivation, all generated modules and tables), output
  directed to temporary directories so the checkout is untouched;
* warm: ``kinetics-sym tables`` (subprocess, warm cache), median of several runs;
* baseline: ``python -c "import sympy"``, so the ratio warm/baseline is machine-independent.

Writes the ``## Symbolic derivation`` section of ``docs/benchmarks.md`` (other sections are
kept). Usage: python benchmarks/bench_derivation.py [--warm-runs 5] [--skip-cold]
"""
from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "benchmarks.md"
SECTION = "## Symbolic derivation"
TARGETS = {"cold": 300.0, "warm": 10.0}


def _timed(cmd: list[str], env: dict) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, env=env, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def _tables_cmd(out: str) -> list[str]:
    exe = shutil.which("kinetics-sym")
    base = [exe] if exe else [sys.executable, "-m", "kinetics_sym.cli.main"]
    return base + ["tables", "--out", out]


def measure(warm_runs: int, skip_cold: bool, cold_topics: list[str] | None = None) -> dict:
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, KINETICS_SYM_CACHE_DIR=str(Path(tmp) / "cache"))
        out_tables, out_gen = str(Path(tmp) / "tables"), str(Path(tmp) / "generated")
        if not skip_cold:
            cmd = [sys.executable, "derivations/all.py", "--tables-dir", out_tables,
                   "--generated-dir", out_gen]
            results["cold"] = _timed(cmd + (["--topics", *cold_topics] if cold_topics else []),
                                     env)
            results["cold_topics"] = cold_topics or ["all"]
        else:
            env = dict(os.environ)  # warm: the user's cache
        _timed(_tables_cmd(out_tables), env)  # make sure the cache is warm
        warm = [_timed(_tables_cmd(out_tables), env) for _ in range(warm_runs)]
        results["warm"] = statistics.median(warm)
        results["warm_runs"] = warm
        results["baseline"] = statistics.median(
            _timed([sys.executable, "-c", "import sympy"], env) for _ in range(3))
    return results


def render(results: dict) -> str:
    import sympy

    lines = [SECTION, "",
             f"Measured {time.strftime('%Y-%m-%d')} by `benchmarks/bench_derivation.py` on "
             f"{platform.platform()}, {platform.processor() or platform.machine()}, "
             f"{os.cpu_count()} CPUs, Python {platform.python_version()}, "
             f"SymPy {sympy.__version__}.", "",
             "| measurement | seconds | target | ratio to `import sympy` |",
             "|---|---:|---:|---:|"]
    base = results["baseline"]
    if "cold" in results:
        lines.append(f"| cold regeneration, topics {', '.join(results['cold_topics'])} "
                     "(`derivations/all.py`, empty cache) "
                     f"| {results['cold']:.1f} | < {TARGETS['cold']:.0f} | "
                     f"{results['cold'] / base:.0f}x |")
    lines.append(f"| warm `kinetics-sym tables` (median of {len(results['warm_runs'])}) | "
                 f"{results['warm']:.2f} | < {TARGETS['warm']:.0f} | "
                 f"{results['warm'] / base:.1f}x |")
    lines.append(f"| baseline `python -c \"import sympy\"` | {base:.2f} | | 1x |")
    from kinetics_sym.pipeline.moments import MOMENT_SKIP

    skipped = sorted(o for orders in MOMENT_SKIP.values() for o in orders)
    lines += ["", "Per-stage timings and expression sizes (`sp.count_ops`) of the last run are "
              "in `tables/metadata.json`."]
    if skipped:
        lines += ["", "The moments topic excludes `pipeline.moments.MOMENT_SKIP` (HS (p, q, r) = "
                  + ", ".join(f"({p}, {q}, {r})" for p, q, r in skipped)
                  + "): each of those takes minutes and GBs to derive with the current engine "
                  "(interrupted after > 10 min under load), so they are not generated yet."]
    lines.append("")
    return "\n".join(lines)


def write_section(text: str) -> None:
    doc = DOC.read_text() if DOC.is_file() else "# Benchmarks\n\n"
    pattern = re.compile(rf"^{re.escape(SECTION)}\n.*?(?=^## |\Z)", re.M | re.S)
    doc = pattern.sub(lambda _: text + "\n", doc) if pattern.search(doc) else (
        doc.rstrip("\n") + "\n\n" + text + "\n")
    DOC.parent.mkdir(exist_ok=True)
    DOC.write_text(doc)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--warm-runs", type=int, default=5)
    parser.add_argument("--skip-cold", action="store_true")
    parser.add_argument("--cold-topics", nargs="+", default=None,
                        help="restrict the cold run to these topics (default: all)")
    args = parser.parse_args(argv)
    results = measure(args.warm_runs, args.skip_cold, args.cold_topics)
    text = render(results)
    write_section(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

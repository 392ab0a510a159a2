"""Benchmark of the symbolic pipeline: cold regeneration, cold and warm tables, the golden test.

* cold regeneration: ``python derivations/all.py`` in a subprocess with a fresh, empty
  ``KINETICS_SYM_CACHE_DIR`` (every derivation, all generated modules and tables), output
  directed to temporary directories so the checkout is untouched; the per-topic totals it
  prints are recorded too (the stage timings that ``tables/metadata.json`` no longer holds);
* cold tables: ``kinetics-sym tables`` (every topic) with another empty cache;
* warm tables: ``kinetics-sym tables`` with the warm cache, median of several runs, over a copy
  of the committed ``tables/`` (each run must write nothing);
* golden test (``--golden``): ``pytest tests/test_golden_generated.py`` with an empty cache, as
  in CI;
* baseline: ``python -c "import sympy"``, so the ratios are machine-independent.

Writes the ``## Symbolic derivation`` section of ``docs/benchmarks.md`` (other sections are
kept). Usage: python benchmarks/bench_derivation.py [--warm-runs 5] [--skip-cold] [--golden]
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


def _timed(cmd: list[str], env: dict) -> tuple[float, str]:
    start = time.perf_counter()
    res = subprocess.run(cmd, env=env, cwd=ROOT, check=True, stdout=subprocess.PIPE,
                         text=True)
    return time.perf_counter() - start, res.stdout


def _tables_cmd(out: str) -> list[str]:
    exe = shutil.which("kinetics-sym")
    base = [exe] if exe else [sys.executable, "-m", "kinetics_sym.cli.main"]
    return base + ["tables", "--out", out, "--quiet"]


def measure(warm_runs: int, skip_cold: bool, golden: bool) -> dict:
    results: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        env = dict(os.environ, KINETICS_SYM_CACHE_DIR=str(tmp / "cache"), KINETICS_SYM_QUIET="1")
        if not skip_cold:
            cmd = [sys.executable, "derivations/all.py", "--quiet", "--tables-dir",
                   str(tmp / "all_tables"), "--generated-dir", str(tmp / "all_generated")]
            results["cold"], out = _timed(cmd, env)
            results["cold_topics"] = {m.group(1): float(m.group(2)) for m in re.finditer(
                r"^\s*(\w+)\s+([\d.]+) s  total$", out, re.M)}
            cold_env = dict(env, KINETICS_SYM_CACHE_DIR=str(tmp / "cache_tables"))
            results["cold_tables"], _ = _timed(_tables_cmd(str(tmp / "cold_tables")), cold_env)
        else:
            env = dict(os.environ, KINETICS_SYM_QUIET="1")  # warm: the user's cache
        warm_dir = tmp / "warm_tables"
        shutil.copytree(ROOT / "tables", warm_dir)
        _timed(_tables_cmd(str(warm_dir)), env)  # make sure the cache is warm
        warm = []
        for _ in range(warm_runs):
            seconds, out = _timed(_tables_cmd(str(warm_dir)), env)
            warm.append(seconds)
            results.setdefault("warm_changed", set()).update(
                re.findall(r"^\s+wrote (.+)$", out, re.M))
        results["warm"] = statistics.median(warm)
        results["warm_runs"] = warm
        if golden:
            genv = dict(env, KINETICS_SYM_CACHE_DIR=str(tmp / "cache_golden"))
            cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                   "tests/test_golden_generated.py"]
            results["golden"], _ = _timed(cmd, genv)
        results["baseline"] = statistics.median(
            _timed([sys.executable, "-c", "import sympy"], env)[0] for _ in range(3))
    return results


def render(results: dict) -> str:
    import sympy

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    lines = [SECTION, "",
             f"Measured {time.strftime('%Y-%m-%d')} by `benchmarks/bench_derivation.py` on "
             f"{platform.platform()}, {platform.processor() or platform.machine()}, "
             f"{os.cpu_count()} CPUs, Python {platform.python_version()}, "
             f"SymPy {sympy.__version__}; load average {load:.1f} at the end of the run "
             "(shared machine: compare the ratios, not the seconds).", "",
             "| measurement | seconds | target | ratio to `import sympy` |",
             "|---|---:|---:|---:|"]
    base = results["baseline"]
    if "cold" in results:
        lines.append("| cold regeneration, every topic (`derivations/all.py`, empty cache) "
                     f"| {results['cold']:.1f} | < {TARGETS['cold']:.0f} | "
                     f"{results['cold'] / base:.0f}x |")
        for topic, seconds in results["cold_topics"].items():
            lines.append(f"| &nbsp;&nbsp;topic `{topic}` (in-process total) | {seconds:.1f} | | "
                         f"{seconds / base:.0f}x |")
        lines.append("| cold `kinetics-sym tables`, every topic (empty cache) | "
                     f"{results['cold_tables']:.1f} | | {results['cold_tables'] / base:.0f}x |")
    lines.append(f"| warm `kinetics-sym tables`, every topic (median of "
                 f"{len(results['warm_runs'])}) | {results['warm']:.2f} | "
                 f"< {TARGETS['warm']:.0f} | {results['warm'] / base:.1f}x |")
    if "golden" in results:
        lines.append("| `pytest tests/test_golden_generated.py`, empty cache (as in CI) | "
                     f"{results['golden']:.1f} | | {results['golden'] / base:.0f}x |")
    lines.append(f"| baseline `python -c \"import sympy\"` | {base:.2f} | | 1x |")
    changed = sorted(results.get("warm_changed", ()))
    lines += ["", "Warm runs over a copy of the committed `tables/` wrote "
              + (f"{len(changed)} file(s): {', '.join(changed)}." if changed else
                 "no file (byte-identical regeneration)."),
              "Per-stage timings are printed by `python derivations/<topic>.py`; the committed "
              "`tables/metadata.json` holds only deterministic content (versions, file hashes, "
              "operation counts)."]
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
    parser.add_argument("--golden", action="store_true",
                        help="also time the golden test with an empty cache (as in CI)")
    args = parser.parse_args(argv)
    results = measure(args.warm_runs, args.skip_cold, args.golden)
    text = render(results)
    write_section(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Generated evaluators against ``sympy.lambdify`` of the derived expressions (not a test).

Run ``python benchmarks/bench_codegen.py [--points 1000000] [--repeats 5] [--largest 8]
[--accuracy-points 200] [--topic NAME ...]``; prints the Markdown of the "Generated evaluators"
section of docs/benchmarks.md. Everything is measured in one run:

(a) every function of every generated module (``kinetics_sym/generated/*.py``): evaluations
    per second on arrays of ``--points`` points drawn over the parameter domain (alpha in
    [0, 1], beta in [-1, 1], kappa in (0, kappa_max], theta log-uniform in [0.1, 10], ...),
    median of ``--repeats`` calls after one warm-up call;
(b) for the ``--largest`` functions by operation count of the derived expression, the same
    timing for ``sympy.lambdify(args, expr, "numpy")`` of the *unsimplified derived expression*
    (the input of the code generator, captured by running each topic's ``build_generated``
    with the generator and its stable rewrite replaced by recorders; the derivations come from
    the disk cache), and the accuracy of both against the same expression evaluated by
    mpmath at 50 digits on ``--accuracy-points`` of the points (median and max relative error,
    with an absolute floor of 1e-300 in the denominator), and that error in units of
    eps * cond, cond = sum |t_i| / |sum t_i| over the terms of the expression's largest sum:
    the floor of any float evaluation of that sum. ``--accuracy-only`` skips the timings.
"""
from __future__ import annotations

import argparse
import importlib
import math
import os
import platform
import statistics
import time
import warnings

import mpmath
import numpy as np
import sympy as sp

from kinetics_sym.model import DIMS

__all__ = ["main", "capture_expressions", "sample"]

#: (low, high, log-uniform) per argument name; kappa's top is the model's kappa_max
_DOMAIN = {"alpha": (0.0, 1.0, False), "beta": (-1.0, 1.0, False), "kappa": (0.02, None, False),
           "theta": (0.1, 10.0, True), "X": (0.0, 1.0, False), "eps": (0.0, 1.0, False),
           "tau": (0.2, 5.0, True), "x": (0.2, 5.0, True), "x_t": (0.2, 5.0, True),
           "xi0": (0.1, 10.0, True),
           "gamma": (0.0, 1.0, False), "r": (0.0, 1.0, False), "a20": (-0.1, 0.1, False),
           "a02": (-0.1, 0.1, False), "a11": (-0.1, 0.1, False), "a00_1": (-0.1, 0.1, False),
           "mu20": (0.5, 5.0, False), "mu02": (0.5, 5.0, False)}


def sample(names, dims, n, rng):
    """Arrays of ``n`` points for the argument ``names`` of a function of model ``dims``."""
    out = []
    for name in names:
        low, high, log = _DOMAIN[name]
        high = DIMS[dims].kappa_max if high is None else high
        u = rng.uniform(0.0, 1.0, n)
        out.append(np.exp(np.log(low) + u * math.log(high / low)) if log
                   else low + u * (high - low))
    return out


def capture_expressions(topics=None):
    """{(module title, function): (title, args, expr)}: what each topic hands to the generator
    (function names repeat across modules, e.g. ``mu_6_6_0`` of disks and spheres),
    without the stable rewrite (the derived expression as the derivation returns it)."""
    from kinetics_sym.pipeline.registry import TOPICS, Stages
    import kinetics_sym.pipeline  # noqa: F401  (registers the topics)

    found = {}
    for name, topic in TOPICS.items():
        if topics and name not in topics or not topic.generated:
            continue
        module = importlib.import_module(topic.build_generated.__module__)
        saved = {k: getattr(module, k) for k in ("generate_module", "rewrite_stable")
                 if hasattr(module, k)}

        def record(exprs, args, **kw):
            title = kw.get("title", "")      # the first docstring line of the module
            for fname, expr in exprs.items():
                a = args[fname] if isinstance(args, dict) else tuple(args)
                found.setdefault((title, fname), (title, tuple(a), expr))
            return ""

        module.generate_module = record
        if "rewrite_stable" in saved:
            module.rewrite_stable = lambda expr, *a, **k: expr
        try:
            topic.build_generated(Stages())
        finally:
            for k, v in saved.items():
                setattr(module, k, v)
    return found


def _median_time(fn, repeats):
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _dims_of(fname):
    return "HS" if fname.endswith("_HS") or fname.endswith("_hs") else "HD"


def _rel_errors(values, exact):
    err = []
    for v, e in zip(values, exact):
        if not math.isfinite(v) or e is None:
            err.append(math.inf if e is not None else 0.0)
            continue
        err.append(abs(v - e) / max(abs(e), 1e-300))
    return np.array(err)


def _mp_values(args, expr, points):
    f = sp.lambdify(args, expr, "mpmath")
    out = []
    with mpmath.workdps(50):
        for p in zip(*points):
            try:
                out.append(float(f(*[mpmath.mpf(float(x)) for x in p])))
            except (ZeroDivisionError, ValueError):
                out.append(None)
    return out


def _conditioning(args, expr, points):
    """Condition number sum_i |t_i| / |sum_i t_i| per point, t_i the terms of the largest sum in
    ``expr`` (mpmath, 30 digits): rounding errors of order eps * cond are the floor of any
    float evaluation of that sum, whatever its form."""
    adds = [e for e in sp.preorder_traversal(expr) if e.is_Add]
    if not adds:
        return np.ones(len(points[0]))
    terms = max(adds, key=lambda e: len(e.args)).args
    funcs = [sp.lambdify(args, t, "mpmath") for t in terms]
    out = []
    with mpmath.workdps(30):
        for p in zip(*points):
            x = [mpmath.mpf(float(v)) for v in p]
            try:
                vals = [f(*x) for f in funcs]
                out.append(float(sum(abs(v) for v in vals) / abs(sum(vals))))
            except (ZeroDivisionError, ValueError):
                out.append(math.inf)
    return np.array(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--largest", type=int, default=8)
    ap.add_argument("--accuracy-points", type=int, default=200)
    ap.add_argument("--topic", action="append")
    ap.add_argument("--accuracy-only", action="store_true",
                    help="skip the timings: only the accuracy (and conditioning) of the largest")
    args = ap.parse_args(argv)
    if args.accuracy_only:
        args.points, args.repeats = max(args.accuracy_points, 1000), 1
    load0 = os.getloadavg()
    derived = capture_expressions(args.topic)
    rows = []
    import kinetics_sym.generated as gen_pkg
    gen_dir = os.path.dirname(gen_pkg.__file__)
    for fname in sorted(f for f in os.listdir(gen_dir) if f.endswith(".py") and f[0] != "_"):
        mod = importlib.import_module(f"kinetics_sym.generated.{fname[:-3]}")
        for name in [n for n in dir(mod) if callable(getattr(mod, n)) and not n.startswith("_")
                     and getattr(getattr(mod, n), "__module__", "") == mod.__name__]:
            func = getattr(mod, name)
            names = func.__code__.co_varnames[:func.__code__.co_argcount]
            seed = len(rows)
            pts = sample(names, _dims_of(name), args.points, np.random.default_rng(seed))
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                t = _median_time(lambda: func(*pts), args.repeats)
            key = ((mod.__doc__ or "").splitlines()[0], name)
            ops = sp.count_ops(derived[key][2]) if key in derived else None
            rows.append({"module": fname[:-3], "name": name, "args": names, "t": t, "ops": ops,
                         "func": func, "seed": seed, "key": key})
            del pts
    big = sorted((r for r in rows if r["ops"] is not None), key=lambda r: -r["ops"])
    compare = []
    for r in big[: args.largest]:
        _, sargs, expr = derived[r["key"]]
        sargs = [s for s in sargs if str(s) in r["args"]] or list(sargs)
        order = [r["args"].index(str(s)) for s in sargs]
        points = sample(r["args"], _dims_of(r["name"]), args.points,
                        np.random.default_rng(r["seed"]))
        pts = [points[i] for i in order]
        lam = sp.lambdify(sargs, expr, "numpy")
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            t_lam = _median_time(lambda: lam(*pts), args.repeats)
            sub = [p[: args.accuracy_points] for p in points]
            sub_l = [p[: args.accuracy_points] for p in pts]
            gen_v = np.broadcast_to(r["func"](*sub), sub[0].shape)
            lam_v = np.broadcast_to(np.asarray(lam(*sub_l), dtype=float), sub[0].shape)
        exact = _mp_values(sargs, expr, sub_l)
        e_gen, e_lam = _rel_errors(gen_v, exact), _rel_errors(lam_v, exact)
        cond = _conditioning(sargs, expr, sub_l)
        compare.append((r, t_lam, e_gen, e_lam, cond))
    load1 = os.getloadavg()
    _print(args, rows, compare, load0, load1)


def _fmt_rate(n, t):
    return f"{n / t / 1e6:.3g}"


def _print(args, rows, compare, load0, load1):
    n = args.points
    print(f"Machine: {platform.platform()}, {platform.machine()}, os.cpu_count() = "
          f"{os.cpu_count()}, Python {platform.python_version()}, NumPy {np.__version__}, "
          f"SymPy {sp.__version__}; load average before/after: {load0[0]:.2f} / {load1[0]:.2f}; "
          f"{n:.0e} points, median of {args.repeats} calls.\n")
    print("### Generated code against sympy.lambdify of the derived expression\n")
    print("| function | ops (derived) | generated (Meval/s) | lambdify (Meval/s) | speed-up "
          "| rel. error generated (median / max) | rel. error lambdify (median / max) "
          "| max error / (eps cond), generated / lambdify | max cond |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    eps = np.finfo(float).eps
    for r, t_lam, e_gen, e_lam, cond in compare:
        print(f"| `{r['module']}.{r['name']}` | {r['ops']} | {_fmt_rate(n, r['t'])} | "
              f"{_fmt_rate(n, t_lam)} | {t_lam / r['t']:.1f}x | "
              f"{np.median(e_gen):.1e} / {np.max(e_gen):.1e} | "
              f"{np.median(e_lam):.1e} / {np.max(e_lam):.1e} | "
              f"{np.max(e_gen / (eps * cond)):.1f} / {np.max(e_lam / (eps * cond)):.1f} | "
              f"{np.max(cond):.1e} |")
    if args.accuracy_only:
        return
    print("\n### Evaluations per second of every generated function\n")
    print("| module | function | arguments | Meval/s |")
    print("|---|---|---|---:|")
    for r in rows:
        print(f"| {r['module']} | `{r['name']}` | {', '.join(r['args'])} | "
              f"{_fmt_rate(n, r['t'])} |")


if __name__ == "__main__":
    main()

"""Regeneration pipeline: derive -> codegen -> ``kinetics_sym/generated/*.py`` and ``tables/``.

One entry point, :func:`regenerate`, is shared by ``kinetics-sym tables`` and the scripts in
``derivations/``. Work is split into *topics*; each topic can build generated modules and/or
tables. Every stage is timed and the size (``sp.count_ops``) of what it produced is recorded in
``tables/metadata.json`` (Devito's ``timed_pass``). Derivations are disk-cached by the derive
layer (:mod:`kinetics_sym.cache`), so a warm ``kinetics-sym tables`` only loads ``srepr`` text,
prints LaTeX and evaluates the generated NumPy code.

All builders return ``{relative path: text}`` without touching the disk, so golden tests can
compare them with the committed files byte by byte.
"""
from __future__ import annotations

import importlib
import json
import os
import platform
import sys
import time
from collections.abc import Iterable
from pathlib import Path

import sympy as sp

from kinetics_sym import __version__
from kinetics_sym.codegen import GENERATOR_VERSION, generate_module, rewrite_stable
from kinetics_sym.symbols import X, alpha, beta, kappa, theta

__all__ = ["TOPICS", "StageTimer", "build_generated", "build_tables", "regenerate",
           "run_script", "GENERATED_DIR", "REPO_TABLES_DIR", "MOMENT_ORDERS", "MOMENT_SKIP",
           "moment_orders"]

GENERATED_DIR = Path(__file__).resolve().parent / "generated"
#: ``tables/`` of the source checkout (editable install / repository layout).
REPO_TABLES_DIR = Path(__file__).resolve().parent.parent / "tables"
MOMENT_ORDERS = ((0, 2, 4, 6), (0, 2, 4, 6), (0, 1, 2))
#: Orders left out of ``generated/moments_ma_<dims>.py`` (numeric.collisional_moment raises a
#: ValueError naming the generated set for them). Empty: the HS r=2 moments (4,4,2) ... (6,6,2),
#: once skipped because the fully expanded integrand took minutes and GBs, now take seconds
#: (centre-of-mass velocities averaged out first, see derive.moments._reduced_hs_integral).
MOMENT_SKIP = {"HD": frozenset(), "HS": frozenset()}


def moment_orders(dims: str) -> list[tuple[int, int, int]]:
    """The (p, q, r) of mu_pq^(r) written to ``generated/moments_ma_<dims>.py``."""
    return [(p, q, r) for p in MOMENT_ORDERS[0] for q in MOMENT_ORDERS[1]
            for r in MOMENT_ORDERS[2] if (p, q, r) not in MOMENT_SKIP[dims]]
NUMERIC_DIMS = ("HD", "HS")
_RATES = ("zeta_Omega", "xi_t", "xi_r", "zeta")
_RATE_ARGS = {"zeta_Omega": (alpha, beta, kappa), "xi_t": (alpha, beta, kappa, theta, X),
              "xi_r": (alpha, beta, kappa, theta, X), "zeta": (alpha, beta, kappa, theta, X),
              "h_theta": (alpha, beta, kappa)}
#: Telescoping anchors of the numerically safe rewrite (see codegen.rewrite_stable): elastic
#: smooth (alpha=1, beta=-1) for the rates, which all vanish there. For h_theta first alpha ->
#: beta (the 1/kappa parts cancel exactly when alpha^2 = beta^2, so the remainder is finite as
#: kappa -> 0 and the divergent part carries the factor beta^2 - alpha^2), then Pidduck beta=1.
_ANCHORS = {"rates": ((alpha, 1), (beta, -1)), "h_theta": ((alpha, beta), (beta, 1))}


class StageTimer:
    """Run pipeline stages, recording wall time and output size of each (for metadata)."""

    def __init__(self):
        self.stages: list[dict] = []

    def run(self, stage: str, func, *args, **kwargs):
        start = time.perf_counter()
        value = func(*args, **kwargs)
        seconds = time.perf_counter() - start
        record = {"stage": stage, "seconds": round(seconds, 4)}
        if isinstance(value, dict) and all(isinstance(v, sp.Basic) for v in value.values()):
            record["count_ops"] = {k: int(sp.count_ops(v)) for k, v in value.items()}
        elif isinstance(value, sp.Basic):
            record["count_ops"] = int(sp.count_ops(value))
        self.stages.append(record)
        return value


def _derive(name: str):
    """The derive-layer module ``kinetics_sym.derive.<name>`` (imported on first use)."""
    return importlib.import_module(f"kinetics_sym.derive.{name}")


# --------------------------------------------------------------------------- generated modules
def _production_module(timer: StageTimer) -> str:
    production = _derive("production")
    exprs, docs = {}, {}
    for dims in NUMERIC_DIMS:
        rates = timer.run(f"derive.production_rates_ma[{dims}]", production.production_rates_ma,
                          dims)
        h = timer.run(f"derive.h_theta[{dims}]", production.h_theta, dims)
        for name in _RATES:
            exprs[f"{name}_{dims}"] = rates[name]
            docs[f"{name}_{dims}"] = (f"{name}* for {dims}, MA (thesis Table "
                                      "energy_production_rates).")
        exprs[f"h_theta_{dims}"] = h
        docs[f"h_theta_{dims}"] = f"h_theta for {dims} (thesis Eq. expr_theta_M)."
    safe = timer.run("codegen.rewrite_stable[production]", lambda: {
        k: rewrite_stable(v, _ANCHORS["h_theta" if k.startswith("h_theta") else "rates"])
        for k, v in exprs.items()})
    args = {k: _RATE_ARGS[k.rsplit("_", 1)[0]] for k in exprs}
    return timer.run("codegen.generate_module[production_ma]", generate_module, safe, args,
                     title="Maxwellian-approximation production rates and h_theta (HD, HS).",
                     docs=docs, regenerate="python derivations/production_rates.py")


def _moment_module(timer: StageTimer, dims: str) -> str:
    moments = _derive("moments")
    exprs, docs = {}, {}
    for p, q, r in moment_orders(dims):
        name = f"mu_{p}_{q}_{r}"
        exprs[name] = timer.run(f"derive.collisional_moment[{p},{q},{r},{dims}]",
                                moments.collisional_moment, p, q, r, dims)
        docs[name] = (f"mu_{p}{q}^({r}) for {dims}, Maxwellian, zero mean spin "
                      "(thesis Eq. coll_mom_IRHS_def).")
    return timer.run(f"codegen.generate_module[moments_ma_{dims.lower()}]", generate_module,
                     exprs, (alpha, beta, kappa, theta),
                     title=f"Collisional moments mu_pq^(r), Maxwellian approximation, {dims}.",
                     docs=docs, regenerate="python derivations/moments.py")


def _moment_job(order: tuple) -> None:
    p, q, r, dims = order
    _derive("moments").collisional_moment(p, q, r, dims)


def _prefetch_moments(jobs: int) -> None:
    """Fill the disk cache with every moment using ``jobs`` worker processes (cold runs).

    Results travel through the on-disk cache, so the main process then only loads ``srepr``
    text. Largest orders are submitted first. No-op for ``jobs <= 1`` or without disk cache.
    """
    if jobs <= 1 or os.environ.get("KINETICS_SYM_NO_DISK_CACHE"):
        return
    from concurrent.futures import ProcessPoolExecutor

    orders = [(p, q, r, d) for d in NUMERIC_DIMS for p, q, r in moment_orders(d)
              if r % 2 == 0 and not (d == "HD" and r)]
    orders.sort(key=lambda o: (o[3] == "HS", o[0] + o[1] + 2 * o[2]), reverse=True)
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        list(pool.map(_moment_job, orders))


def build_generated(topics: Iterable[str], timer: StageTimer | None = None,
                    jobs: int | None = None) -> dict[str, str]:
    """Sources of the generated modules of ``topics``: ``{"production_ma.py": text, ...}``.

    ``jobs`` worker processes (default: ``os.cpu_count()``) pre-compute the collisional moments
    into the disk cache before the (sequential, deterministic) code generation.
    """
    timer = timer or StageTimer()
    out = {}
    for topic in topics:
        if topic == "production_rates":
            out["production_ma.py"] = _production_module(timer)
        elif topic == "moments":
            timer.run("derive.prefetch_moments[parallel]", _prefetch_moments,
                      (os.cpu_count() or 1) if jobs is None else jobs)
            for dims in NUMERIC_DIMS:
                out[f"moments_ma_{dims.lower()}.py"] = _moment_module(timer, dims)
        elif topic == "tails":
            out["tails.py"] = _derive("tails").generated_module(timer)
        elif topic == "sonine":  # Sonine approximation: see kinetics_sym/regenerate_sonine.py
            from kinetics_sym.regenerate_sonine import sonine_module

            out["sonine_hcs.py"] = sonine_module(timer)
    return out


def build_tables(topics: Iterable[str], timer: StageTimer | None = None) -> dict[str, str]:
    """Text of the tables of ``topics``: ``{"energy_production_rates.csv": text, ...}``."""
    from kinetics_sym import tables

    timer = timer or StageTimer()
    out = {}
    for topic in topics:
        if topic == "two_body":
            epr = timer.run("derive.epr_two_body_table",
                            _derive("two_body").epr_two_body_table)
            out.update(timer.run("tables.epr_2body", tables.format_epr_2body, epr))
        elif topic == "production_rates":
            production = _derive("production")
            rates = {d: timer.run(f"derive.production_rates_ma[{d}]",
                                  production.production_rates_ma, d)
                     for d in ("general", *NUMERIC_DIMS)}
            out.update(timer.run("tables.energy_production_rates",
                                 tables.format_energy_production_rates, rates))
            out.update(timer.run("tables.theta_hcs_ma", tables.format_theta_hcs))
        elif topic == "tails":
            out.update(timer.run("tables.tail_exponents_ma", _derive("tails").tail_tables))
        elif topic == "sonine":
            from kinetics_sym.regenerate_sonine import sonine_tables

            out.update(sonine_tables(timer))
    return out


TOPICS = {"two_body": ("tables",), "production_rates": ("generated", "tables"),
          "moments": ("generated",), "tails": ("generated", "tables"),
          "sonine": ("generated", "tables")}


def _write(directory: Path, files: dict[str, str]) -> list[str]:
    directory.mkdir(parents=True, exist_ok=True)
    changed = []
    for name, text in files.items():
        path = directory / name
        if not path.is_file() or path.read_text() != text:
            path.write_text(text)
            changed.append(str(path))
    return changed


def _reload_generated(names: Iterable[str]) -> None:
    importlib.invalidate_caches()
    for name in names:
        module = f"kinetics_sym.generated.{name[:-3]}"
        if module in sys.modules:
            importlib.reload(sys.modules[module])


def regenerate(topics: Iterable[str] = ("two_body", "production_rates"), *,
               tables_dir: str | Path = "tables", generated_dir: str | Path | None = None,
               with_generated: bool = False) -> dict:
    """Regenerate generated modules (optional) and tables of ``topics``; return the metadata.

    Parameters
    ----------
    topics : iterable of str
        Keys of :data:`TOPICS`.
    tables_dir : path
        Output directory of the tables and ``metadata.json``.
    generated_dir : path, optional
        Output directory of generated modules (default: the package's ``generated/``).
    with_generated : bool
        Also rewrite the generated NumPy modules (needed after a derivation changed).
    """
    topics = list(topics)
    for t in topics:
        if t not in TOPICS:
            raise ValueError(f"topic={t!r} is not allowed; allowed values: {', '.join(TOPICS)}")
    records, changed = {}, []
    for topic in topics:
        timer, start = StageTimer(), time.perf_counter()
        if with_generated and "generated" in TOPICS[topic]:
            gen = build_generated([topic], timer)
            changed += _write(Path(generated_dir or GENERATED_DIR), gen)
            _reload_generated(gen)
        if "tables" in TOPICS[topic]:
            changed += _write(Path(tables_dir), build_tables([topic], timer))
        records[topic] = {"stages": timer.stages,
                          "total_seconds": round(time.perf_counter() - start, 3)}
    meta = _update_metadata(Path(tables_dir), records)
    meta["changed"] = changed
    return meta


def _update_metadata(tables_dir: Path, records: dict) -> dict:
    path = tables_dir / "metadata.json"
    try:
        meta = json.loads(path.read_text())
    except (OSError, ValueError):
        meta = {}
    meta.update({"generator": f"kinetics_sym.codegen {GENERATOR_VERSION}",
                 "kinetics_sym": __version__, "sympy": sp.__version__,
                 "python": platform.python_version(), "machine": platform.machine()})
    meta.setdefault("topics", {}).update(records)
    tables_dir.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(meta, indent=2, sort_keys=True) + "\n")
    return meta


def run_script(topics: Iterable[str], argv: list[str] | None = None) -> dict:
    """Command-line driver of the ``derivations/<topic>.py`` scripts.

    Regenerates the generated modules and tables of ``topics`` (by default into the source
    tree) and prints one line per stage with its time and expression size.
    """
    import argparse

    parser = argparse.ArgumentParser(description=f"Regenerate topics: {', '.join(topics)}")
    parser.add_argument("--tables-dir", default=str(REPO_TABLES_DIR))
    parser.add_argument("--generated-dir", default=str(GENERATED_DIR))
    parser.add_argument("--topics", nargs="+", choices=list(TOPICS), default=list(topics))
    args = parser.parse_args(argv)
    topics = args.topics
    meta = regenerate(topics, tables_dir=args.tables_dir, generated_dir=args.generated_dir,
                      with_generated=True)
    for topic in topics:
        record = meta["topics"][topic]
        for stage in record["stages"]:
            ops = stage.get("count_ops")
            size = sum(ops.values()) if isinstance(ops, dict) else ops
            print(f"{topic:>16}  {stage['seconds']:9.3f} s  ops={size}  {stage['stage']}")
        print(f"{topic:>16}  {record['total_seconds']:9.3f} s  total")
    for path in meta["changed"]:
        print(f"wrote {path}")
    return meta

"""Topic ``moments``: collisional moments mu_pq^(r), Maxwellian, zero mean spin.

Generated modules ``moments_ma_hd.py`` and ``moments_ma_hs.py``: ``mu_<p>_<q>_<r>(alpha, beta,
kappa, theta)`` for the orders of :func:`moment_orders` (thesis Eq. coll_mom_IRHS_def), from
:func:`kinetics_sym.derive.moments.collisional_moment`. No table.

Cold, this is the most expensive derivation after the Sonine one: the moments are first computed
in parallel worker processes (:func:`prefetch_moments`), whose results reach the main process
through the disk cache; code generation is then sequential and deterministic.
"""
from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed

from kinetics_sym.codegen import generate_module
from kinetics_sym.derive import moments
from kinetics_sym.pipeline.registry import Stages, Topic, register_topic
from kinetics_sym.progress import progress
from kinetics_sym.symbols import alpha, beta, kappa, theta

__all__ = ["TOPIC", "MOMENT_ORDERS", "MOMENT_SKIP", "build_generated", "moment_orders",
           "prefetch_moments"]

NUMERIC_DIMS = ("HD", "HS")
MOMENT_ORDERS = ((0, 2, 4, 6), (0, 2, 4, 6), (0, 1, 2))
#: Orders left out of ``generated/moments_ma_<dims>.py`` (numeric.collisional_moment raises a
#: ValueError naming the generated set for them). Empty: the HS r=2 moments (4,4,2) ... (6,6,2),
#: once skipped because the fully expanded integrand took minutes and GBs, now take seconds
#: (centre-of-mass velocities averaged out first, see derive.moments_reduced_hs).
MOMENT_SKIP = {"HD": frozenset(), "HS": frozenset()}


def moment_orders(dims: str) -> list[tuple[int, int, int]]:
    """The (p, q, r) of mu_pq^(r) written to ``generated/moments_ma_<dims>.py``."""
    return [(p, q, r) for p in MOMENT_ORDERS[0] for q in MOMENT_ORDERS[1]
            for r in MOMENT_ORDERS[2] if (p, q, r) not in MOMENT_SKIP[dims]]


def _moment_job(order: tuple) -> None:
    p, q, r, dims = order
    moments.collisional_moment(p, q, r, dims)


def prefetch_moments(jobs: int | None = None, quiet: bool | None = None, bar=None) -> int:
    """Fill the disk cache with every generated moment using ``jobs`` worker processes.

    Results travel through the on-disk cache, so the main process then only loads ``srepr``
    text. Orders already cached are skipped; the largest are submitted first. Progress: the postfix of ``bar`` (the pipeline's
    display) counts finished orders, or a display of its own without ``bar``. Returns the number
    of orders derived (0 for ``jobs <= 1``, without disk cache, or with a warm cache).
    """
    jobs = (os.cpu_count() or 1) if jobs is None else jobs
    if jobs <= 1 or os.environ.get("KINETICS_SYM_NO_DISK_CACHE"):
        return 0
    orders = [(p, q, r, d) for d in NUMERIC_DIMS for p, q, r in moment_orders(d)
              if not moments.is_moment_cached(p, q, r, d)]
    if not orders:   # warm cache: nothing to prefetch
        return 0
    orders.sort(key=lambda o: (o[3] == "HS", o[0] + o[1] + 2 * o[2]), reverse=True)
    own, shown = bar is None, time.monotonic()
    if own:
        bar = progress(total=len(orders), desc="moments (parallel)", unit="moment", quiet=quiet)
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for done, future in enumerate(as_completed([pool.submit(_moment_job, o)
                                                    for o in orders]), 1):
            future.result()
            if own:
                bar.update(1)
            else:
                bar.set_postfix_str(f"moments: prefetch {done}/{len(orders)} (parallel)",
                                    refresh=False)
                if time.monotonic() - shown >= bar.mininterval:   # as sparse as the display
                    bar.refresh()
                    shown = time.monotonic()
    if own:
        bar.close()
    return len(orders)


def _moment_module(stages: Stages, dims: str) -> str:
    exprs, docs = {}, {}
    for p, q, r in moment_orders(dims):
        name = f"mu_{p}_{q}_{r}"
        exprs[name] = stages.run(f"derive.collisional_moment[{p},{q},{r},{dims}]",
                                 moments.collisional_moment, p, q, r, dims)
        docs[name] = (f"mu_{p}{q}^({r}) for {dims}, Maxwellian, zero mean spin "
                      "(thesis Eq. coll_mom_IRHS_def).")
    return stages.run(f"codegen.generate_module[moments_ma_{dims.lower()}]", generate_module,
                      exprs, (alpha, beta, kappa, theta),
                      title=f"Collisional moments mu_pq^(r), Maxwellian approximation, {dims}.",
                      docs=docs, regenerate="python derivations/moments.py")


def build_generated(stages: Stages) -> dict[str, str]:
    """``moments_ma_hd.py`` and ``moments_ma_hs.py`` (cold: parallel prefetch first)."""
    quiet = stages.bar is None or stages.bar.disable
    stages.run("derive.prefetch_moments[parallel]", prefetch_moments, None, quiet,
               None if quiet else stages.bar)
    return {f"moments_ma_{dims.lower()}.py": _moment_module(stages, dims)
            for dims in NUMERIC_DIMS}


TOPIC = register_topic(Topic(
    name="moments",
    description="Collisional moments mu_pq^(r), Maxwellian, p, q <= 6, r <= 2 (thesis Eq. "
                "coll_mom_IRHS_def).",
    build_generated=build_generated,
    generated=("moments_ma_hd.py", "moments_ma_hs.py"),
))

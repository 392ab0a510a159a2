"""Reduced collisional moments mu_pq^(r) (Maxwellian approximation).

Orders in :data:`MOMENT_ORDERS` are evaluated by the generated
``kinetics_sym/generated/moments_ma_{hd,hs}.py`` (SymPy is never imported). Any other order is
derived on demand by the SymPy engine (:func:`kinetics_sym.derive.moments.collisional_moment`,
imported lazily; its result is cached on disk), printed by the code generator
(:func:`kinetics_sym.codegen.generate_module`) and the evaluator is kept in memory for the
session; a message on the ``kinetics_sym`` logger (stderr by default) says so, with the time.
"""
from __future__ import annotations

import functools
import logging
import time

import numpy as np

from kinetics_sym.model import check_order, check_param, get_dims
from kinetics_sym.numeric.registry import finish, generated

__all__ = ["MOMENT_ORDERS", "collisional_moment", "derived_moment"]

#: Orders (p, q, r) of mu_pq^(r) that have generated evaluators (Maxwellian approximation).
MOMENT_ORDERS = {"p": (0, 2, 4, 6), "q": (0, 2, 4, 6), "r": (0, 1, 2)}

log = logging.getLogger("kinetics_sym")


@functools.cache
def derived_moment(p: int, q: int, r: int, dims: str):
    """NumPy evaluator ``f(alpha=, beta=, kappa=, theta=)`` of mu_pq^(r) derived now by SymPy.

    For orders outside the generated set. The expression comes from the disk-cached derivation,
    the function from the same code generator as the generated modules (no ``lambdify``); the
    evaluator is cached in memory. Logs (``kinetics_sym`` logger, WARNING) the time taken.
    """
    t0 = time.perf_counter()
    from kinetics_sym.codegen import generate_module
    from kinetics_sym.derive.moments import collisional_moment as derive_moment
    from kinetics_sym.symbols import alpha, beta, kappa, theta

    name = f"mu_{p}_{q}_{r}"
    expr = derive_moment(p, q, r, dims)
    source = generate_module({name: expr}, (alpha, beta, kappa, theta),
                             title=f"On-demand collisional moment {name}, {dims}.",
                             regenerate="kinetics_sym.numeric.moments.derived_moment")
    namespace: dict = {}
    exec(compile(source, f"<derived {name} {dims}>", "exec"), namespace)
    log.warning("mu_%d%d^(%d) for %s is outside the generated set: derived with SymPy in %.2f s "
                "(derivation cached on disk, evaluator in memory for this session)",
                p, q, r, dims, time.perf_counter() - t0)
    return namespace[name]


def collisional_moment(p: int, q: int, r: int, dims: str, *, alpha, beta, kappa, theta):
    """Reduced collisional moment mu_pq^(r), thesis Eq. (coll_mom_IRHS_def), Maxwellian.

    Two-temperature Maxwellian with zero mean spin; p, q even integers >= 0, r integer >= 0.
    For disks (HD) c.w = 0 identically, so every r > 0 moment vanishes; odd r vanish for
    both geometries under the zero-mean-spin Maxwellian. mu_20 = d_t K_{d_t} xi_t* / 2.
    p, q in {0, 2, 4, 6}, r in {0, 1, 2} (:data:`MOMENT_ORDERS`) use the generated evaluators;
    other orders are derived on first use (:func:`derived_moment`: seconds, then cached).

    >>> collisional_moment(0, 0, 0, "HS", alpha=0.5, beta=0.0, kappa=0.4, theta=1.0)
    0.0
    """
    p, q, r = check_order("p", p, even=True), check_order("q", q, even=True), check_order("r", r)
    d = get_dims(dims)
    values = {n: check_param(n, v) for n, v in
              (("alpha", alpha), ("beta", beta), ("kappa", kappa), ("theta", theta))}
    func = getattr(generated(f"moments_ma_{d.name.lower()}"), f"mu_{p}_{q}_{r}", None)
    if func is None:
        func = derived_moment(p, q, r, d.name)
    with np.errstate(divide="ignore", invalid="ignore"):
        return finish(func(**values))

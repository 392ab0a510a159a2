"""Reduced collisional moments mu_pq^(r) (Maxwellian approximation), generated evaluators.

Orders in :data:`MOMENT_ORDERS` are evaluated by ``kinetics_sym/generated/moments_ma_{hd,hs}.py``.
"""
from __future__ import annotations

import numpy as np

from kinetics_sym.model import check_order, check_param, get_dims
from kinetics_sym.numeric.registry import finish, generated

__all__ = ["MOMENT_ORDERS", "collisional_moment"]

#: Orders (p, q, r) of mu_pq^(r) that have generated evaluators (Maxwellian approximation).
MOMENT_ORDERS = {"p": (0, 2, 4, 6), "q": (0, 2, 4, 6), "r": (0, 1, 2)}


def collisional_moment(p: int, q: int, r: int, dims: str, *, alpha, beta, kappa, theta):
    """Reduced collisional moment mu_pq^(r), thesis Eq. (coll_mom_IRHS_def), Maxwellian.

    Two-temperature Maxwellian with zero mean spin; p, q in {0, 2, 4, 6}, r in {0, 1, 2}.
    For disks (HD) c.w = 0 identically, so every r > 0 moment vanishes; odd r vanish for
    both geometries under the zero-mean-spin Maxwellian. mu_20 = d_t K_{d_t} xi_t* / 2.

    >>> collisional_moment(0, 0, 0, "HS", alpha=0.5, beta=0.0, kappa=0.4, theta=1.0)
    0.0
    """
    p, q, r = check_order("p", p, even=True), check_order("q", q, even=True), check_order("r", r)
    for name, value in (("p", p), ("q", q), ("r", r)):
        if value not in MOMENT_ORDERS[name]:
            raise ValueError(f"{name}={value} is outside the generated set; allowed values: "
                             f"{', '.join(map(str, MOMENT_ORDERS[name]))}")
    d = get_dims(dims)
    values = {n: check_param(n, v) for n, v in
              (("alpha", alpha), ("beta", beta), ("kappa", kappa), ("theta", theta))}
    module = generated(f"moments_ma_{d.name.lower()}")
    func = getattr(module, f"mu_{p}_{q}_{r}", None)
    if func is None:
        raise ValueError(f"(p, q, r)=({p}, {q}, {r}) is outside the generated set for {d.name}; "
                         f"allowed: {', '.join(n[3:] for n in module.__all__)}")
    with np.errstate(divide="ignore", invalid="ignore"):
        return finish(func(**values))


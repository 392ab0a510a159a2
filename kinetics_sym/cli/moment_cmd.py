"""``kinetics-sym moment P Q R --dims {HD,HS} --alpha A --beta B --kappa K --theta T``.

Reduced collisional moment mu_PQ^(R), Maxwellian approximation, zero mean spin
(:func:`kinetics_sym.numeric.collisional_moment`). Orders outside the generated set are derived
by the SymPy engine on first use (a message on stderr gives the time; cached afterwards).
"""
from __future__ import annotations

from kinetics_sym.cli._common import emit, parse_float, parse_int
from kinetics_sym.model import RANGES

__all__ = ["register", "run"]

_PARAMS = ("alpha", "beta", "kappa", "theta")


def register(subparsers) -> None:
    p = subparsers.add_parser("moment", help="collisional moment mu_pq^(r) (Maxwellian)")
    for name in ("P", "Q", "R"):
        p.add_argument(name, help=f"order {name.lower()}: even integers >= 0 for p, q, "
                                  "integers >= 0 for r (p, q <= 6, r <= 2: generated; other "
                                  "orders are derived with SymPy on first use)")
    p.add_argument("--dims", help="HD (disks) or HS (spheres)")
    for name in _PARAMS:
        p.add_argument(f"--{name}", metavar=name[0].upper())
    p.add_argument("--json", action="store_true", help="print a JSON record")
    p.set_defaults(func=run)


def run(args) -> int:
    from kinetics_sym.numeric import collisional_moment

    order = {n: parse_int(n, getattr(args, n.upper())) for n in ("p", "q", "r")}
    params = {n: parse_float(n, getattr(args, n)) for n in _PARAMS}
    for name, value in params.items():
        if value is None:
            raise ValueError(f"--{name} is required; allowed range: {RANGES[name][4]}")
    value = collisional_moment(order["p"], order["q"], order["r"], args.dims, **params)
    quantity = f"mu_{order['p']}{order['q']}^({order['r']})"
    emit(quantity, float(value), {**order, "dims": args.dims, **params}, args.json)
    return 0

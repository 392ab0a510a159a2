"""``kinetics-sym eval QUANTITY --dims {HD,HS} --alpha A --beta B --kappa K [--theta T] [--X X]``.

Optional quantity parameters: ``--variant`` (Sonine quantities), ``--tail-model`` (gamma_w);
driven states: ``--driving splitting|drag`` with ``--eps`` / ``--xi0 --gamma``, ``--T0 --theta0``
(eps_cr) and ``--T`` (thermal_distance, T/T_st).

Evaluates a named quantity of the numeric registry (:func:`kinetics_sym.numeric.evaluate`).
"""
from __future__ import annotations

from kinetics_sym.cli._common import emit, parse_float

__all__ = ["register", "run"]

_PARAMS = ("alpha", "beta", "kappa", "theta", "X", "eps", "xi0", "gamma", "T0", "theta0", "T")


def register(subparsers) -> None:
    from kinetics_sym.numeric import list_quantities

    p = subparsers.add_parser(
        "eval", help="evaluate a named quantity (MA production rates, theta_hcs, ...)",
        description=f"Quantities: {', '.join(list_quantities())}.")
    p.add_argument("quantity", help="quantity name, e.g. theta_hcs, xi_t, zeta")
    p.add_argument("--dims", help="HD (disks) or HS (spheres)")
    p.add_argument("--approx", default="ma", help="approximation (default: ma)")
    for name in _PARAMS:
        p.add_argument(f"--{name}", metavar=name[0].upper() if name != "X" else "X")
    p.add_argument("--driving", help="thermostat of a driven-state quantity: splitting or drag")
    p.add_argument("--variant", help="linearisation variant (Sonine quantities only)")
    p.add_argument("--tail-model", dest="tail_model",
                   help="gamma_w closure: loss (default) or loss_gain")
    p.add_argument("--json", action="store_true", help="print a JSON record")
    p.set_defaults(func=run)


def run(args) -> int:
    from kinetics_sym.numeric import evaluate

    params = {n: parse_float(n, getattr(args, n)) for n in _PARAMS}
    params = {k: v for k, v in params.items() if v is not None}
    if getattr(args, "variant", None):
        params["variant"] = args.variant
    if getattr(args, "tail_model", None):
        params["tail_model"] = args.tail_model
    if getattr(args, "driving", None):
        params["driving"] = args.driving
    value = evaluate(args.quantity, args.dims, approx=args.approx, **params)
    emit(args.quantity, float(value), {"dims": args.dims, "approx": args.approx, **params},
         args.json)
    return 0

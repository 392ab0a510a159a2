"""``kinetics-sym evolve``: integrate the homogeneous ODEs in the collisional time s.

``kinetics-sym evolve --dims HD --alpha .9 --beta 0 --kappa .5 --theta0 1 [--a20 ..] [--a02 ..]
[--a11 ..] [--a00_1 ..] --s-max 20 [--approx ma|sonine] [--variant nonlinear|linear]
[--points N] [--json]`` prints the time series of theta and the cumulants
(:func:`kinetics_sym.numeric.sonine.evolve`).
"""
from __future__ import annotations

import json

from kinetics_sym.cli._common import parse_float

__all__ = ["register", "run"]

_CUMULANTS = ("a20", "a02", "a11", "a00_1")


def register(subparsers) -> None:
    p = subparsers.add_parser("evolve", help="integrate the MA / Sonine ODEs for theta and "
                                             "the cumulants in s")
    p.add_argument("--dims", required=True, help="HD (disks) or HS (spheres)")
    for name in ("alpha", "beta", "kappa", "theta0"):
        p.add_argument(f"--{name}", required=True)
    for name in _CUMULANTS:
        p.add_argument(f"--{name}", help=f"initial {name} (default 0; sonine only)")
    p.add_argument("--s-max", required=True, dest="s_max", help="final collisional time s")
    p.add_argument("--approx", default="sonine", help="ma or sonine (default)")
    p.add_argument("--variant", default=None, help="Sonine variant: nonlinear (default), linear")
    p.add_argument("--points", default="101", help="number of output times (default 101)")
    p.add_argument("--json", action="store_true", help="print one JSON record")
    p.set_defaults(func=run)


def run(args) -> int:
    from kinetics_sym.numeric.sonine import DEFAULT_ROUGH, cumulant_names, evolve

    names = cumulant_names(args.dims)
    cums = {}
    for n in _CUMULANTS:
        v = parse_float(n, getattr(args, n))
        if v is not None:
            if n not in names:
                raise ValueError(f"--{n} is not allowed for dims={args.dims}; allowed: "
                                 f"{', '.join(names)}")
            if args.approx == "ma":
                raise ValueError(f"--{n} is not allowed with approx=ma (cumulants are 0 there)")
            cums[n] = v
    points = int(parse_float("points", args.points))
    out = evolve(args.dims, alpha=parse_float("alpha", args.alpha),
                 beta=parse_float("beta", args.beta), kappa=parse_float("kappa", args.kappa),
                 theta0=parse_float("theta0", args.theta0), s_max=parse_float("s-max", args.s_max),
                 approx=args.approx, variant=args.variant or DEFAULT_ROUGH, n_points=points,
                 **cums)
    if args.json:
        print(json.dumps({"dims": args.dims, "approx": args.approx,
                          **{k: [float(x) for x in v] for k, v in out.items()}}))
    else:
        keys = list(out)
        print(" ".join(f"{k:>14}" for k in keys))
        for i in range(len(out["s"])):
            print(" ".join(f"{float(out[k][i]):14.8g}" for k in keys))
    return 0

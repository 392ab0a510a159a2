"""``kinetics-sym stability-maps``: HCS stability maps over (alpha, beta) for several kappa.

Writes ``<out-dir>/stability_maps_hd.png`` and ``_hs.png`` (one panel per kappa: dominant
instability, highly unstable region hatched, Article 8's points) and the byte-reproducible
``<tables-dir>/stability_maps.csv`` (fixed coarse grid) of :mod:`kinetics_sym.stability_maps`.
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser("stability-maps", help="HCS stability maps over (alpha, beta): "
                                                     "figures + CSV")
    p.add_argument("--out-dir", default="docs/figures",
                   help="directory of the PNG figures (default: ./docs/figures)")
    p.add_argument("--tables-dir", default="tables",
                   help="directory of stability_maps.csv (default: ./tables)")
    p.add_argument("--grid", default="161",
                   help="points per axis of the figures (integer >= 5; default 161)")
    p.add_argument("--dims", action="append", choices=("HD", "HS"), default=None,
                   help="only these dims (repeatable; default: HD and HS)")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(func=run)


def _directory(name: str, text: str) -> Path:
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise ValueError(f"{name}={text!r} is not a directory")
    path.mkdir(parents=True, exist_ok=True)
    return path


def run(args) -> int:
    from kinetics_sym import stability_maps as sm

    try:
        grid = int(args.grid)
    except ValueError:
        raise ValueError(f"grid={args.grid!r} is not allowed; allowed: an integer >= 5") from None
    sm.map_grid(grid)  # validates before any work
    out_dir = _directory("out-dir", args.out_dir)
    tables_dir = _directory("tables-dir", args.tables_dir)
    for dims in args.dims or ("HD", "HS"):
        path = out_dir / f"stability_maps_{dims.lower()}.png"
        fractions = sm.plot_maps(dims, path, n=grid, quiet=args.quiet)
        print(f"wrote {path}")
        for k, frac in fractions.items():
            print(f"  {dims} kappa={k:.4g}: vortex {frac['vortex']:.3f}, cluster "
                  f"{frac['cluster']:.3f}, highly unstable {frac['highly_unstable']:.3f}")
    csv = tables_dir / "stability_maps.csv"
    text = sm.map_csv()
    changed = not csv.exists() or csv.read_text() != text
    if changed:
        csv.write_text(text)
    print(f"{'wrote' if changed else 'unchanged'} {csv}")
    return 0

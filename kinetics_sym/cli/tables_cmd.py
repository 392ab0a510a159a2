"""``kinetics-sym tables``: regenerate ``tables/`` (and, optionally, the generated modules).

Writes CSV + LaTeX of Table EPR_2body, Table energy_production_rates and a theta_HCS grid, plus
``metadata.json`` with stage timings and expression sizes (:func:`kinetics_sym.regenerate`).
"""
from __future__ import annotations

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser("tables", help="regenerate tables/ (CSV + LaTeX + metadata)")
    p.add_argument("--out", default="tables", help="output directory (default: ./tables)")
    p.add_argument("--with-generated", action="store_true",
                   help="also rewrite kinetics_sym/generated/ (slow for the moments topic)")
    p.add_argument("--topics", nargs="+", default=None,
                   help="topics (default: two_body production_rates; add moments with "
                        "--with-generated)")
    p.set_defaults(func=run)


def run(args) -> int:
    from kinetics_sym.regenerate import regenerate

    topics = args.topics or ["two_body", "production_rates"]
    meta = regenerate(topics, tables_dir=args.out, with_generated=args.with_generated)
    total = sum(meta["topics"][t]["total_seconds"] for t in topics)
    print(f"kinetics-sym tables: {len(meta['changed'])} file(s) changed, "
          f"{total:.2f} s ({', '.join(topics)}) -> {args.out}")
    for path in meta["changed"]:
        print(f"  wrote {path}")
    return 0

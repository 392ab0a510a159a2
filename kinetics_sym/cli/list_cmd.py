"""``kinetics-sym list [--json]``: every registered quantity with its approximations, parameters,
ranges and summary (:func:`kinetics_sym.numeric.registry.describe_quantities`)."""
from __future__ import annotations

import json

__all__ = ["format_list", "register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser("list", help="list every quantity of eval (approximations, "
                                           "parameters, ranges)")
    p.add_argument("--json", action="store_true", help="print one JSON list of records")
    p.set_defaults(func=run)


def format_list(records: list[dict]) -> str:
    """Plain text: one block per quantity name, one line per approximation."""
    lines, last = [], None
    for r in records:
        if r["name"] != last:
            lines.append(("" if last is None else "\n") + r["name"])
            last = r["name"]
        params = ", ".join(f"{k} in {v}" for k, v in r["params"].items())
        opt = ", ".join(f"{k}={o['default']}" + (f" ({', '.join(o['allowed'])})"
                                               if isinstance(o["allowed"], list) else
                                               f" in {o['allowed']}" if o["allowed"] else "")
                        for k, o in r["optional"].items())
        lines.append(f"  --approx {r['approx']}: {r['summary']}")
        lines.append(f"    dims {', '.join(r['dims'])}; {params}" + (f"; optional {opt}"
                                                                      if opt else ""))
    if any(r["kappa_max"] for r in records):
        lines.append("\nkappa above the solid-body limit (1 for HD, 2/3 for HS) is evaluated "
                     "with a warning.")
    return "\n".join(lines)


def run(args) -> int:
    from kinetics_sym.numeric.registry import describe_quantities

    records = describe_quantities()
    print(json.dumps(records) if args.json else format_list(records))
    return 0

"""``kinetics-sym tables``: regenerate every topic's tables (and, optionally, generated modules).

Runs the topics of :data:`kinetics_sym.pipeline.TOPICS` (all by default, ``--topic`` selects
some) through :func:`kinetics_sym.pipeline.regenerate`: CSV + LaTeX tables and a deterministic
``metadata.json`` (versions, file hashes, expression sizes; no timings, so that a second run on
an unchanged tree changes no byte). Fast with a warm derivation cache; cold derivations show
their progress on stderr (``--quiet`` silences it).
"""
from __future__ import annotations

__all__ = ["register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser("tables", help="regenerate tables/ (CSV + LaTeX + metadata) of "
                                             "every topic")
    p.add_argument("--out", default="tables",
                   help="output directory, relative to the working directory (default: tables)")
    p.add_argument("--topic", action="append", default=None, metavar="TOPIC",
                   help="regenerate only this topic (repeatable; default: every topic; "
                        "see --list)")
    p.add_argument("--with-generated", action="store_true",
                   help="also rebuild the generated NumPy modules (slow when cold)")
    p.add_argument("--generated-dir", default=None,
                   help="output directory of the generated modules (default: the package's "
                        "kinetics_sym/generated/)")
    p.add_argument("--list", action="store_true", help="list the topics and exit")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(func=run)


def run(args) -> int:
    from kinetics_sym.pipeline import TOPICS, regenerate

    if args.list:
        for topic in TOPICS.values():
            print(f"{topic.name:<18} {topic.description}")
        return 0
    result = regenerate(args.topic, tables_dir=args.out, generated_dir=args.generated_dir,
                        with_generated=args.with_generated, quiet=args.quiet)
    topics = list(result["seconds"])
    total = sum(result["seconds"].values())
    print(f"kinetics-sym tables: {len(result['changed'])} file(s) changed, "
          f"{total:.2f} s ({', '.join(topics)}) -> {args.out}")
    for path in result["changed"]:
        print(f"  wrote {path}")
    return 0

"""``kinetics-sym dsmc SCENE --out DIR [--resume] [--quiet]``: run a DSMC scene (thin wrapper)."""
from __future__ import annotations

import json

__all__ = ["register", "run_dsmc_command"]


def register(subparsers) -> None:
    """Add the ``dsmc`` subcommand."""
    p = subparsers.add_parser("dsmc", help="run a DSMC scene (TOML or JSON)",
                              description="Run a DSMC scene and write timeseries.csv, "
                              "summary.json and checkpoints to DIR.")
    p.add_argument("scene", help="scene file (.toml or .json)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--resume", action="store_true",
                   help="resume from the checkpoints in DIR")
    p.add_argument("--quiet", "--no-progress", dest="quiet", action="store_true",
                   help="no progress display on stderr")
    p.set_defaults(func=run_dsmc_command)


def run_dsmc_command(args) -> int:
    from kinetics_sym.dsmc import load_scene, run_scene

    scene = load_scene(args.scene)
    summary = run_scene(scene, args.out, resume=args.resume, progress=not args.quiet)
    brief = {k: summary[k] for k in ("collisions_per_second", "wall_time_s", "bound_violations")}
    brief["final"] = summary["final"]
    print(json.dumps(brief, indent=2))
    return 0

"""Parameter sweeps: one sweep file, local processes by default, dask.distributed on a cluster.

Public API::

    sweep = load_sweep("docs/sweeps/quick.toml")
    result = run_sweep(sweep, "runs/quick")                   # local processes, one per core
    result = run_sweep(sweep, "runs/quick", scheduler="local")  # a dask LocalCluster
    result["table"]                                           # pandas DataFrame, one row a point

See docs/sweeps.md for the file layout, the output directory, resuming and running on a cluster.
"""
from __future__ import annotations

from kinetics_sym.sweep.point import run_point
from kinetics_sym.sweep.runner import SweepResult, point_dir, run_sweep
from kinetics_sym.sweep.spec import (
    Axis,
    Point,
    Sweep,
    TheorySpec,
    load_sweep,
    parse_sweep,
    point_hash,
    point_seed,
)

__all__ = ["Axis", "Point", "Sweep", "SweepResult", "TheorySpec", "load_sweep", "parse_sweep",
           "point_dir", "point_hash", "point_seed", "run_point", "run_sweep"]

"""Output of DSMC runs: incremental CSV, summary.json, atomic checkpoints and final states."""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

__all__ = ["CsvAppender", "write_json_atomic", "save_checkpoint", "load_checkpoint",
           "save_state", "load_state", "truncate_csv"]


def _fmt(x) -> str:
    if isinstance(x, (float, np.floating)):
        return repr(float(x))
    return str(x)


class CsvAppender:
    """Append rows to a CSV file, writing the header once and flushing every row."""

    def __init__(self, path: Path, columns: list[str]):
        self.path, self.columns = Path(path), list(columns)
        new = not self.path.exists() or self.path.stat().st_size == 0
        self.fh = open(self.path, "a", newline="")
        if new:
            self.fh.write(",".join(self.columns) + "\n")
            self.fh.flush()

    def append(self, row: dict) -> None:
        self.fh.write(",".join(_fmt(row.get(c, "")) for c in self.columns) + "\n")
        self.fh.flush()

    def close(self) -> None:
        self.fh.close()


def truncate_csv(path: Path, n_rows: int) -> None:
    """Keep the header and the first ``n_rows`` data rows of a CSV file (for --resume)."""
    path = Path(path)
    if not path.exists():
        return
    lines = path.read_text().splitlines(keepends=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text("".join(lines[: 1 + n_rows]))
    os.replace(tmp, path)


def write_json_atomic(path: Path, obj) -> None:
    """Write JSON through a temporary file and an atomic rename."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(obj, indent=2, default=_jsonable))
    os.replace(tmp, path)


def _jsonable(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON-serialisable: {type(x)}")


def save_checkpoint(path: Path, arrays: dict, meta: dict) -> None:
    """Atomically write arrays plus a JSON meta block (RNG state, counters) to ``path`` (.npz)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp.npz")
    payload = {k: v for k, v in arrays.items() if v is not None}
    payload["_meta"] = np.frombuffer(json.dumps(meta, default=_jsonable).encode(), dtype=np.uint8)
    with open(tmp, "wb") as fh:
        np.savez(fh, **payload)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def load_checkpoint(path: Path) -> tuple[dict, dict]:
    """Inverse of :func:`save_checkpoint`."""
    with np.load(path) as z:
        meta = json.loads(bytes(z["_meta"]).decode())
        arrays = {k: z[k].copy() for k in z.files if k != "_meta"}
    return arrays, meta


def save_state(path: Path, v: np.ndarray, w: np.ndarray | None, meta: dict) -> None:
    """Save a final state (true velocities in scene units) for ``initial.type = 'file'``."""
    save_checkpoint(path, {"v": v, "w": w}, meta)


def load_state(path: str | Path) -> tuple[np.ndarray, np.ndarray | None, dict]:
    """Load a state saved by :func:`save_state` (a run directory or the .npz file itself)."""
    path = Path(path)
    if path.is_dir():
        path = path / "final_state.npz"
    if not path.exists():
        raise ValueError(f"initial.path={str(path)!r} does not exist; allowed: a DSMC output "
                         "directory containing final_state.npz, or such a file")
    arrays, meta = load_checkpoint(path)
    return arrays["v"], arrays.get("w"), meta

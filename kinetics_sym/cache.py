"""On-disk cache of derived SymPy expressions, stored as ``srepr`` text (never pickle).

The key hashes the function name, its canonical arguments, the package and SymPy versions and the
source of the module that defines the function (FFCx signatures / Devito's Signer). Writes are
atomic (temporary file, then rename); a corrupt entry is recomputed. ``KINETICS_SYM_CACHE_DIR``
overrides the location; :func:`clear_cache` empties it.
"""
from __future__ import annotations

import functools
import hashlib
import inspect
import os
import sys
import tempfile
from pathlib import Path

__all__ = ["cache_dir", "disk_cached", "clear_cache", "source_hash"]

_DEFAULT = Path.home() / ".cache" / "kinetics_sym"


def cache_dir() -> Path:
    """Directory of the disk cache (``$KINETICS_SYM_CACHE_DIR`` or ``~/.cache/kinetics_sym``)."""
    return Path(os.environ.get("KINETICS_SYM_CACHE_DIR", _DEFAULT))


def clear_cache() -> int:
    """Delete every cache entry; returns the number of files removed."""
    n = 0
    d = cache_dir()
    if d.is_dir():
        for f in d.glob("*.srepr"):
            f.unlink(missing_ok=True)
            n += 1
    return n


@functools.lru_cache(maxsize=None)
def source_hash(module_name: str) -> str:
    """SHA-256 of a module's source text (part of every cache key of that module)."""
    src = inspect.getsource(sys.modules[module_name])
    return hashlib.sha256(src.encode()).hexdigest()


def _key(func, args, kwargs) -> str:
    import sympy

    from kinetics_sym import __version__

    parts = [func.__module__, func.__qualname__, repr(args), repr(sorted(kwargs.items())),
             __version__, sympy.__version__, source_hash(func.__module__)]
    return hashlib.sha256("\x1f".join(parts).encode()).hexdigest()[:32]


def disk_cached(func):
    """Decorator: memoise ``func`` in memory and on disk.

    ``func`` must take hashable arguments with stable ``repr`` and return a SymPy object, or a
    dict / tuple of them (anything whose ``srepr`` round-trips through ``sympy.sympify``).
    """
    import sympy as sp

    @functools.lru_cache(maxsize=None)
    def wrapper(*args, **kwargs):
        if os.environ.get("KINETICS_SYM_NO_DISK_CACHE"):
            return func(*args, **kwargs)
        path = cache_dir() / f"{func.__name__}-{_key(func, args, kwargs)}.srepr"
        if path.is_file():
            try:
                return _load(path.read_text(), sp)
            except Exception:  # corrupt entry: recompute
                path.unlink(missing_ok=True)
        value = func(*args, **kwargs)
        _store(path, value, sp)
        return value

    wrapper.__wrapped__ = func
    return functools.wraps(func)(wrapper)


def _load(text: str, sp):
    kind, _, body = text.partition("\n")
    obj = eval(body, sp.__dict__.copy())  # srepr text produced by _store only
    if kind == "dict":
        return {str(k): v for k, v in obj}
    return obj


def _store(path: Path, value, sp) -> None:
    if isinstance(value, dict):
        text = "dict\n" + "[" + ", ".join(
            f"({k!r}, {sp.srepr(v)})" for k, v in value.items()) + "]"
    else:
        text = "expr\n" + sp.srepr(value)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)

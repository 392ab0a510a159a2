"""Progress reporting for long work (DSMC runs and replicas, cold derivations, validations, sweeps).

One maintained library, tqdm, draws every progress display of the project:

* on a terminal, a live bar (``tqdm.auto`` also renders in notebooks);
* when stderr is not a terminal (CI logs, pipes, files), sparse plain lines, one every
  ``interval`` seconds at most, with no carriage returns;
* nothing at all with ``quiet=True`` (the ``--quiet`` flag of the CLI) or when the environment
  variable ``KINETICS_SYM_QUIET`` is set to a non-empty value.

>>> [x * x for x in progress(range(4), desc="demo", quiet=True)]
[0, 1, 4, 9]
"""
from __future__ import annotations

import os
import sys

__all__ = ["progress", "is_quiet"]

#: seconds between two plain lines when stderr is not a terminal
LINE_INTERVAL = 15.0


def is_quiet(quiet: bool | None = None) -> bool:
    """True when progress must be silent: ``quiet`` is true, or ``$KINETICS_SYM_QUIET`` is set."""
    return bool(quiet) or bool(os.environ.get("KINETICS_SYM_QUIET"))


class _LineWriter:
    """File-like object that turns tqdm's carriage-return refreshes into separate lines."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text: str) -> None:
        line = text.replace("\r", "").strip()
        if line:
            self.stream.write(line + "\n")

    def flush(self) -> None:
        self.stream.flush()


def progress(iterable=None, *, total=None, desc: str = "", unit: str = "it",
             quiet: bool | None = None, interval: float = LINE_INTERVAL, **kwargs):
    """A tqdm progress display over ``iterable`` (or a manual one with ``total``).

    Parameters
    ----------
    iterable : iterable, optional
        Wrapped and iterated like ``tqdm(iterable)``.
    total : float, optional
        Total amount of work (for ``bar.update(n)`` use, or when ``iterable`` has no length).
    desc, unit : str
        Label and unit shown with the count.
    quiet : bool, optional
        No output at all (also ``$KINETICS_SYM_QUIET``).
    interval : float
        Minimum seconds between two plain lines when stderr is not a terminal.
    **kwargs
        Passed to ``tqdm`` (e.g. ``unit_scale``, ``leave``, ``position``).

    Returns
    -------
    tqdm.tqdm
        Use as an iterator or a context manager; ``bar.update(n)``, ``bar.set_postfix(...)``.
    """
    from tqdm.auto import tqdm

    disable = is_quiet(quiet)
    stream = sys.stderr
    tty = hasattr(stream, "isatty") and stream.isatty()
    notebook = "ipykernel" in sys.modules   # tqdm.auto draws a widget there
    if not disable and not tty and not notebook:
        kwargs.setdefault("mininterval", interval)
        kwargs.setdefault("maxinterval", max(interval, 60.0))
        kwargs.setdefault("ncols", 100)
        kwargs.setdefault("ascii", True)
        kwargs["file"] = _LineWriter(stream)
        from tqdm import tqdm as plain   # no notebook widget outside a terminal or notebook

        return plain(iterable, total=total, desc=desc, unit=unit, disable=disable, **kwargs)
    return tqdm(iterable, total=total, desc=desc, unit=unit, disable=disable, **kwargs)

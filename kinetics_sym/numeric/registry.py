"""Registry of named numeric quantities: ``evaluate``, listing, hooks, shared helpers.

Scripts and the CLI share one registry of named quantities, keyed by ``(name, approx)``. Each
topic module of :mod:`kinetics_sym.numeric` (``ma``, ``sonine``, ``tails``, ...) registers its
quantities with :func:`register_quantity` and, where needed, hooks with :func:`register_hook`
(e.g. the tails topic warns for divergent cumulants: every quantity tagged ``"cumulant"``).
This module imports no topic and never imports SymPy.

>>> import kinetics_sym.numeric                      # registers every topic
>>> evaluate("zeta_Omega", "HD", alpha=0.9, beta=-1.0, kappa=0.5)   # smooth: no spin change
0.0
"""
from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kinetics_sym.model import RANGES, get_dims

__all__ = [
    "HOOKS", "QUANTITIES", "Quantity", "evaluate", "finish", "generated", "list_quantities",
    "register_hook", "register_quantity",
]


@dataclass(frozen=True)
class Quantity:
    """One entry of the registry: a named, documented, validated numeric function.

    ``tags`` name the hooks that apply (see :func:`register_hook`), e.g. ``("cumulant",)``.
    """

    name: str
    approx: str
    params: tuple[str, ...]
    optional: tuple[str, ...]
    func: Callable
    summary: str
    tags: tuple[str, ...] = ()


#: (name, approx) -> :class:`Quantity`
QUANTITIES: dict[tuple[str, str], Quantity] = {}
#: tag -> hooks ``hook(entry, dims, params)`` run by :func:`evaluate` before the evaluation
HOOKS: dict[str, list[Callable]] = {}


def register_quantity(name: str, *, params: tuple[str, ...], optional: tuple[str, ...] = (),
                      approx: str = "ma", summary: str = "", tags: tuple[str, ...] = ()):
    """Decorator adding ``func(dims, **params)`` to :data:`QUANTITIES` under ``(name, approx)``."""
    def decorate(func):
        QUANTITIES[(name, approx)] = Quantity(name, approx, tuple(params), tuple(optional), func,
                                              summary or (func.__doc__ or "").split("\n")[0],
                                              tuple(tags))
        return func
    return decorate


def register_hook(tag: str, hook: Callable) -> Callable:
    """Run ``hook(entry, dims, params)`` in :func:`evaluate` for every quantity tagged ``tag``."""
    HOOKS.setdefault(tag, []).append(hook)
    return hook


def list_quantities(approx: str | None = None) -> list[str]:
    """Names of the registered quantities (for one approximation, or all), sorted."""
    return sorted({n for n, a in QUANTITIES if approx is None or a == approx})


def evaluate(quantity: str, dims: str, approx: str = "ma", **params):
    """Evaluate a registered quantity by name: ``evaluate("xi_t", "HD", alpha=.9, ...)``.

    Raises ValueError for an unknown quantity / approximation / dims, for a missing or
    unexpected parameter, or for a parameter outside its range.
    """
    names = list_quantities()
    if quantity not in names:
        raise ValueError(f"quantity={quantity!r} is not allowed; allowed values: "
                         f"{', '.join(names)}")
    approxes = sorted(a for n, a in QUANTITIES if n == quantity)
    if approx not in approxes:
        raise ValueError(f"approx={approx!r} is not allowed for {quantity}; allowed values: "
                         f"{', '.join(approxes)}")
    entry = QUANTITIES[(quantity, approx)]
    get_dims(dims)
    allowed = entry.params + entry.optional
    for key in params:
        if key not in allowed:
            raise ValueError(f"{key} is not a parameter of {quantity}; "
                             f"allowed parameters: {', '.join(allowed)}")
    for key in entry.params:
        if params.get(key) is None:
            raise ValueError(f"{key} is required for {quantity}; allowed range: "
                             f"{RANGES[key][4]}")
    for tag in entry.tags:
        for hook in HOOKS.get(tag, ()):
            hook(entry, dims, params)
    return entry.func(dims, **{k: v for k, v in params.items() if v is not None})


# --------------------------------------------------------------------------- helpers
def generated(module: str):
    """The generated module ``kinetics_sym.generated.<module>`` (imported on first use)."""
    return importlib.import_module(f"kinetics_sym.generated.{module}")


def finish(value):
    """A float for 0-d results, else a float ndarray (a copy)."""
    arr = np.asarray(value, dtype=float)
    return float(arr) if arr.ndim == 0 else np.array(arr)

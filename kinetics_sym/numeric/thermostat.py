"""Shared helpers of the driven-state numerics (:mod:`.splitting`, :mod:`.drag`, :mod:`.driven`).

Array points without a steady state become NaN with one counted :class:`DrivenStateWarning`
(``errors="raise"``: ValueError); a scalar input raises.
"""
from __future__ import annotations

import warnings

import numpy as np

from kinetics_sym.model import check_param
from kinetics_sym.numeric.registry import generated

__all__ = ["DrivenStateWarning", "nan_points", "check_errors", "need_driving", "required",
           "driven_module"]


class DrivenStateWarning(UserWarning):
    """Some points of an array have no steady state (they are NaN)."""


def driven_module():
    return generated("driven_ma")


def nan_points(value, bad, what: str, errors: str):
    bad = np.asarray(bad, dtype=bool)
    if np.any(bad):
        if errors == "raise" or bad.ndim == 0:
            raise ValueError(what)
        warnings.warn(f"{int(bad.sum())} point(s) set to NaN: {what}", DrivenStateWarning,
                      stacklevel=4)
        value = np.where(bad, np.nan, value)
    return value


def check_errors(errors):
    if errors not in ("nan", "raise"):
        raise ValueError(f"errors={errors!r} is not allowed; allowed values: nan, raise")


def need_driving(driving, allowed, quantity):
    if driving not in allowed:
        raise ValueError(f"driving={driving!r} is not allowed for {quantity}; allowed values: "
                         f"{', '.join(allowed)}")


def required(quantity, **params):
    for k, v in params.items():
        if v is None:
            raise ValueError(f"{k} is required for {quantity}")
    return {k: check_param(k, v) for k, v in params.items()}



"""Helpers shared by the eval / moment subcommands: strict number parsing and output."""
from __future__ import annotations

import json
import math

__all__ = ["parse_float", "parse_int", "emit"]


def parse_float(name: str, text: str | None) -> float | None:
    """Parse ``--name`` as a float; ValueError (one line, naming the parameter) otherwise."""
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"{name}={text!r} is not a number") from None


def parse_int(name: str, text: str) -> int:
    """Parse a moment order; ValueError naming the order and the allowed values otherwise."""
    try:
        return int(text)
    except ValueError:
        raise ValueError(f"{name}={text!r} is not an integer; allowed: even integers >= 0 "
                         "for p and q, integers >= 0 for r") from None


def emit(quantity: str, value: float, params: dict, as_json: bool) -> None:
    """Print a scalar result, plain (repr of the float) or as the JSON record of issue 2."""
    if as_json:
        print(json.dumps({"quantity": quantity, "value": value, "params": params}))
    else:
        print("inf" if math.isinf(value) else repr(value))

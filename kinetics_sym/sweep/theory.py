"""Theory columns of a sweep: evaluator values (``kinetics_sym.evaluate``) at each point.

A point's evaluator parameters come from its scene (:func:`scene_params`: dims, alpha, beta,
kappa and the driving's eps, xi0, gamma) or, in an evaluator-only sweep, from its ``[params]``.
Each quantity receives the parameters it declares (required and optional), plus the fixed
``params`` of its ``[[theory]]`` entry (e.g. ``tail_model = "loss_gain"``).
"""
from __future__ import annotations

import warnings

__all__ = ["scene_params", "theory_value", "theory_columns"]


def scene_params(scene) -> dict:
    """Evaluator parameters of a parsed :class:`kinetics_sym.dsmc.Scene` (same units)."""
    params = {"dims": scene.dims, "alpha": scene.alpha, "beta": scene.beta, "kappa": scene.kappa}
    drv = scene.driving
    if drv.type == "splitting":
        params["eps"] = drv.eps
    elif drv.type == "langevin":
        params.update(xi0=drv.xi0, gamma=drv.gamma)
    return params


def theory_value(quantity: str, approx: str, params: dict, extra: dict) -> float:
    """``evaluate(quantity, dims, approx, ...)`` with the parameters the quantity accepts.

    Raises ValueError (from the evaluator) when the point is outside the quantity's range.
    """
    from kinetics_sym.numeric import QUANTITIES, evaluate

    entry = QUANTITIES[(quantity, approx)]
    accepted = set(entry.params) | set(entry.optional)
    kwargs = {k: v for k, v in params.items() if k in accepted}
    kwargs.update(extra)
    if "dims" not in params:
        raise ValueError(f"dims is required for {quantity}; allowed values: HD, HS")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # a NaN here is recorded with its reason below
        return float(evaluate(quantity, params["dims"], approx=approx, **kwargs))


def theory_columns(specs, params: dict) -> tuple[dict, dict]:
    """Values of every theory column at one point, and the reason of each NaN.

    Returns ``(values, errors)``: ``values[column]`` is a float (NaN where the quantity does not
    exist at this point, e.g. ``a00_1`` for disks); ``errors[column]`` says why.
    """
    values, errors = {}, {}
    for spec in specs:
        try:
            values[spec.column] = theory_value(spec.quantity, spec.approx, params, spec.params)
        except (ValueError, ArithmeticError, NotImplementedError) as exc:
            values[spec.column] = float("nan")
            errors[spec.column] = f"{type(exc).__name__}: {exc}"
        else:
            if values[spec.column] != values[spec.column]:
                errors[spec.column] = "the evaluator returned NaN (no solution at this point)"
    return values, errors

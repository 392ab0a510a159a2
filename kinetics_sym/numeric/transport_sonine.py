"""Sonine-corrected NSF transport coefficients and flux rates (``approx="sonine"``).

Thin wrappers over ``kinetics_sym/generated/transport_sonine.py`` (derived in
:mod:`kinetics_sym.derive.chapman_enskog_sonine`; docs/transport.md, "Sonine-corrected
transport"): f^(0) is the HCS of the rough Sonine truncation, with theta and the cumulants
a20, a02, a11 (a00_1 for spheres) of the Sonine HCS of the same variant
(:func:`kinetics_sym.numeric.sonine.fixed_points`: ``"linear"`` by default, or
``"nonlinear"``), evaluated vectorised over the parameter grid. Registered under
``approx="sonine"``, with the names and units of the MA quantities
(:mod:`kinetics_sym.numeric.transport`): ``eta``, ``eta_b``, ``lambda``, ``lambda_t``,
``lambda_r``, ``mu``, ``mu_t``, ``mu_r``, ``xi``, the relaxation rates ``nu_eta``, ``nu_tt``,
``nu_tr``, ``nu_rt``, ``nu_rr`` (units of nu, at the Sonine HCS) and ``k_perp``, ``k_par``,
``L_c``.

Points without a Sonine HCS (beta = -1; no fixed point of the theta balance) are NaN with the
call's one counted :class:`~kinetics_sym.numeric.registry.MissingValueWarning` (reported by the
HCS solver), or a ValueError with ``errors="raise"``. Where a cumulant exceeds the breakdown
limit a :class:`~kinetics_sym.numeric.sonine.SonineBreakdownWarning` is issued (the values are
returned: the truncation, not the evaluation, is in doubt).

>>> from kinetics_sym.numeric import evaluate
>>> round(evaluate("eta", "HS", alpha=1.0, beta=1.0, kappa=0.4, approx="sonine"), 12)
1.05
"""
from __future__ import annotations

import numpy as np

from kinetics_sym.model import get_dims
from kinetics_sym.numeric.waves import wave_numbers
from kinetics_sym.numeric.registry import finish, generated, register_quantity
from kinetics_sym.numeric.sonine import (DEFAULT_ROUGH, ROUGH_VARIANTS, _warn_breakdown,
                                         broadcast_params, fixed_points)

__all__ = ["SONINE_NAMES", "sonine_transport", "hcs_arguments"]

COEFFICIENTS = ("eta", "eta_b", "lambda", "lambda_t", "lambda_r", "mu", "mu_t", "mu_r", "xi")
RATES = ("nu_eta", "nu_tt", "nu_tr", "nu_rt", "nu_rr")
#: every name of the generated Sonine module, per dims (k_perp2, k_par2: squared wave numbers)
SONINE_NAMES = COEFFICIENTS + RATES + ("zeta", "k_perp2", "k_par2")


def hcs_arguments(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """(theta, a20, a02, a11[, a00_1]) of the Sonine HCS as arrays of the broadcast shape.

    Rows without an HCS are NaN (reported through the registry's missing-point mechanism).
    """
    if variant not in ROUGH_VARIANTS:
        raise ValueError(f"variant={variant!r} is not allowed; allowed values: "
                         f"{', '.join(ROUGH_VARIANTS)}")
    d = get_dims(dims).name
    (a, b, k), shape = broadcast_params(alpha, beta, kappa)
    x, _ = fixed_points(d, a, b, k, variant)
    _warn_breakdown(d, x, a, b, k, stacklevel=6)
    return (a.reshape(shape), b.reshape(shape), k.reshape(shape),
            tuple(x[:, i].reshape(shape) for i in range(x.shape[1])))


def sonine_transport(name, dims: str, *, alpha, beta, kappa,
                     variant: str = DEFAULT_ROUGH):
    """Evaluate the generated ``name`` (one of :data:`SONINE_NAMES`) at the Sonine HCS.

    Broadcasts over arrays; NaN where no Sonine HCS exists. ``name`` may be a tuple of names:
    then a tuple of values comes back, all at one solve of the HCS fixed point.
    """
    names = (name,) if isinstance(name, str) else tuple(name)
    for n in names:
        if n not in SONINE_NAMES:
            raise ValueError(f"name={n!r} is not allowed; allowed values: "
                             f"{', '.join(SONINE_NAMES)}")
    d = get_dims(dims).name
    a, b, k, state = hcs_arguments(dims, alpha=alpha, beta=beta, kappa=kappa, variant=variant)
    bad = ~np.all([np.isfinite(s) for s in state], axis=0)
    state = tuple(np.where(bad, 1.0 if i == 0 else 0.0, s) for i, s in enumerate(state))
    module = generated("transport_sonine")
    values = []
    for n in names:
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            values.append(finish(np.where(bad, np.nan, getattr(module, f"{n}_{d}")(a, b, k,
                                                                                  *state))))
    return values[0] if isinstance(name, str) else tuple(values)


_CHOICES = {"variant": ROUGH_VARIANTS}


def _register(name: str, summary: str):
    @register_quantity(name, params=("alpha", "beta", "kappa"), optional=("variant",),
                       approx="sonine", summary=summary, choices=_CHOICES)
    def func(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
        return sonine_transport(name, dims, alpha=alpha, beta=beta, kappa=kappa,
                                variant=variant)

    func.__name__ = func.__qualname__ = f"{name}_sonine"
    func.__doc__ = (f"{summary} (Chapman-Enskog, Sonine HCS f^(0), first Sonine; "
                    "docs/transport.md).")
    return func


_SUMMARIES = {
    "eta": "Shear viscosity eta* = eta/eta_0(T_t)",
    "eta_b": "Bulk viscosity eta_b* = eta_b/eta_0(T_t)",
    "lambda": "Thermal conductivity lambda* = lambda/lambda_0(T_t)",
    "lambda_t": "Translational part of lambda*",
    "lambda_r": "Rotational part of lambda*",
    "mu": "Dufour-like coefficient mu* = n mu/(T_t lambda_0(T_t))",
    "mu_t": "Translational part of mu*",
    "mu_r": "Rotational part of mu*",
    "xi": "Cooling-rate transport coefficient xi, zeta^(1) = -xi div u",
    "nu_eta": "Shear-stress relaxation rate nu_eta* at the Sonine HCS (units of nu)",
    "nu_tt": "Heat-flux rate nu_tt* (q_t on q_t) at the Sonine HCS (units of nu)",
    "nu_tr": "Heat-flux rate nu_tr* (q_r on q_t) at the Sonine HCS (units of nu)",
    "nu_rt": "Heat-flux rate nu_rt* (q_t on q_r) at the Sonine HCS (units of nu)",
    "nu_rr": "Heat-flux rate nu_rr* (q_r on q_r) at the Sonine HCS (units of nu)",
}
REGISTERED = {n: _register(n, s) for n, s in _SUMMARIES.items()}


def _wave_numbers(dims, alpha, beta, kappa, variant):
    kp2, kl2 = sonine_transport(("k_perp2", "k_par2"), dims, alpha=alpha, beta=beta,
                                kappa=kappa, variant=variant)
    return wave_numbers(np.asarray(kp2), np.asarray(kl2))


def _register_wave(name, index, summary):
    @register_quantity(name, params=("alpha", "beta", "kappa"), optional=("variant",),
                       approx="sonine", summary=summary, choices=_CHOICES)
    def func(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
        kp, kl = _wave_numbers(dims, alpha, beta, kappa, variant)
        if index == 2:
            with np.errstate(divide="ignore"):
                return finish(2 * np.pi / np.fmax(kp, kl))
        return finish((kp, kl)[index])

    func.__name__ = func.__qualname__ = f"{name}_sonine"
    func.__doc__ = f"{summary} (linearised NSF about the HCS, Sonine-corrected coefficients)."
    return func


REGISTERED.update({
    "k_perp": _register_wave("k_perp", 0, "Critical wave number k_perp ell of the shear mode"),
    "k_par": _register_wave("k_par", 1, "Critical wave number k_par ell of the longitudinal "
                            "modes (inf in the highly unstable region)"),
    "L_c": _register_wave("L_c", 2, "Critical length 2 pi/max(k_perp, k_par) in units of ell"),
})

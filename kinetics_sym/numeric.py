"""Numeric API: named quantities evaluated by the generated NumPy evaluators (never SymPy).

Every public function takes keyword parameters, broadcasts over arrays, validates ranges through
:func:`kinetics_sym.model.check_param` and returns a float (scalar inputs) or a float ndarray.
Scripts and the CLI share one registry of named quantities, keyed by ``(name, approx)``; adding
a quantity (e.g. a Sonine-approximation one) is one :func:`register_quantity` decoration.

>>> theta_hcs("HS", alpha=1.0, beta=1.0, kappa=0.4)   # Pidduck: equipartition
1.0
>>> evaluate("zeta_Omega", "HD", alpha=0.9, beta=-1.0, kappa=0.5)   # smooth: no spin change
0.0
"""
from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kinetics_sym.model import RANGES, check_order, check_param, get_dims

__all__ = [
    "Quantity", "QUANTITIES", "register_quantity", "list_quantities", "evaluate",
    "theta_hcs", "h_theta", "zeta_Omega", "xi_t", "xi_r", "zeta", "collisional_moment",
    "MOMENT_ORDERS",
]

#: Orders (p, q, r) of mu_pq^(r) that have generated evaluators (Maxwellian approximation).
MOMENT_ORDERS = {"p": (0, 2, 4, 6), "q": (0, 2, 4, 6), "r": (0, 1, 2)}


@dataclass(frozen=True)
class Quantity:
    """One entry of the registry: a named, documented, validated numeric function."""

    name: str
    approx: str
    params: tuple[str, ...]
    optional: tuple[str, ...]
    func: Callable
    summary: str


#: (name, approx) -> :class:`Quantity`
QUANTITIES: dict[tuple[str, str], Quantity] = {}


def register_quantity(name: str, *, params: tuple[str, ...], optional: tuple[str, ...] = (),
                      approx: str = "ma", summary: str = ""):
    """Decorator adding ``func(dims, **params)`` to :data:`QUANTITIES` under ``(name, approx)``."""
    def decorate(func):
        QUANTITIES[(name, approx)] = Quantity(name, approx, tuple(params), tuple(optional), func,
                                              summary or (func.__doc__ or "").split("\n")[0])
        return func
    return decorate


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
    if quantity.startswith("a"):   # cumulants: warn when an algebraic tail makes them diverge
        from kinetics_sym.numeric_tails import warn_if_divergent
        warn_if_divergent(quantity, dims, approx=approx, **params)
    return entry.func(dims, **{k: v for k, v in params.items() if v is not None})


# --------------------------------------------------------------------------- helpers
def _generated(module: str):
    return importlib.import_module(f"kinetics_sym.generated.{module}")


def _finish(value):
    arr = np.asarray(value, dtype=float)
    return float(arr) if arr.ndim == 0 else np.array(arr)


def _production(name: str, dims: str, **params):
    d = get_dims(dims)
    values = {k: check_param(k, v) for k, v in params.items()}
    func = getattr(_generated("production_ma"), f"{name}_{d.name}")
    with np.errstate(divide="ignore", invalid="ignore"):
        return _finish(func(**values))


# --------------------------------------------------------------------------- quantities
@register_quantity("zeta_Omega", params=("alpha", "beta", "kappa"))
def zeta_Omega(dims: str, *, alpha, beta, kappa):
    """Reduced mean-spin production rate zeta_Omega* (thesis Table energy_production_rates, MA).

    >>> zeta_Omega("HS", alpha=0.5, beta=1.0, kappa=1.0)   # 2/d_t (1+beta)/(1+kappa)
    0.6666666666666666
    """
    return _production("zeta_Omega", dims, alpha=alpha, beta=beta, kappa=kappa)


@register_quantity("xi_t", params=("alpha", "beta", "kappa", "theta"), optional=("X",))
def xi_t(dims: str, *, alpha, beta, kappa, theta, X=0.0):
    """Reduced translational energy production rate xi_t* (Table energy_production_rates, MA).

    ``X`` is the mean-spin fraction X-tilde = I Omega_bar^2 / (d_r T_r) (0 in the HCS).
    """
    return _production("xi_t", dims, alpha=alpha, beta=beta, kappa=kappa, theta=theta, X=X)


@register_quantity("xi_r", params=("alpha", "beta", "kappa", "theta"), optional=("X",))
def xi_r(dims: str, *, alpha, beta, kappa, theta, X=0.0):
    """Reduced rotational energy production rate xi_r* (Table energy_production_rates, MA)."""
    return _production("xi_r", dims, alpha=alpha, beta=beta, kappa=kappa, theta=theta, X=X)


@register_quantity("zeta", params=("alpha", "beta", "kappa", "theta"), optional=("X",))
def zeta(dims: str, *, alpha, beta, kappa, theta, X=0.0):
    """Reduced cooling rate zeta* = zeta/nu (Table energy_production_rates, MA)."""
    return _production("zeta", dims, alpha=alpha, beta=beta, kappa=kappa, theta=theta, X=X)


@register_quantity("h_theta", params=("alpha", "beta", "kappa"))
def h_theta(dims: str, *, alpha, beta, kappa):
    """h_theta of thesis Eq. (expr_theta_M); +inf at beta = -1 (alpha < 1), NaN at alpha=1=-beta.

    Evaluated in the telescoped form written by the code generator (explicit factors
    (1 - alpha) and (1 - beta), pole (1 + beta)^-2 never cancelled against large terms).
    """
    d = get_dims(dims)
    a, b, k = (check_param(n, v) for n, v in (("alpha", alpha), ("beta", beta), ("kappa", kappa)))
    func = getattr(_generated("production_ma"), f"h_theta_{d.name}")
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        h = np.asarray(func(alpha=a, beta=b, kappa=k), dtype=float)
        h = np.where(np.asarray(b) == -1.0, np.where(np.asarray(a) < 1.0, np.inf, np.nan), h)
    return _finish(h)


@register_quantity("theta_hcs", params=("alpha", "beta", "kappa"))
def theta_hcs(dims: str, *, alpha, beta, kappa):
    """HCS rotational-to-translational temperature ratio, MA, thesis Eq. (expr_theta_M).

    theta = sqrt(h^2 + d_t/d_r) + h with h = h_theta(alpha, beta, kappa), evaluated without
    cancellation: for h < 0 as (d_t/d_r) / (sqrt(h^2 + d_t/d_r) - h), and with sqrt(h^2 + r)
    computed as |h| sqrt(1 + r/h^2) for huge |h|.

    Hard corners
    ------------
    * beta -> -1 (quasi-smooth): h ~ (1 - alpha^2)/(1 + beta)^2 -> +inf, so theta -> inf.
      At exactly beta = -1 (smooth particles) collisions never touch the rotational energy,
      T_r stays constant while T_t decays, and no finite HCS ratio exists: **inf** is returned
      (for alpha < 1). For alpha = 1, beta = -1 (elastic smooth) nothing is dissipated and
      every theta is stationary: there is no HCS, and a ValueError says so (the limit
      beta -> -1 at alpha = 1 is 0, the limit alpha -> 1 at beta = -1 is inf).
    * kappa -> 0: h ~ (beta^2 - alpha^2)/kappa diverges; float evaluation follows the limit
      (theta -> inf or -> 0) for any kappa representable above ~1e-300.
    * Pidduck (alpha = beta = 1): theta = 1 exactly (equipartition).

    >>> theta_hcs("HD", alpha=1.0, beta=1.0, kappa=0.5)
    1.0
    >>> theta_hcs("HS", alpha=0.9, beta=-1.0, kappa=0.4)
    inf
    """
    d = get_dims(dims)
    r = d.d_t / d.d_r
    a, b = np.broadcast_arrays(check_param("alpha", alpha), check_param("beta", beta))
    if np.any((a == 1.0) & (b == -1.0)):
        raise ValueError("alpha=1.0, beta=-1.0 (elastic smooth) has no HCS: every theta is "
                         "stationary; allowed: alpha < 1 or beta > -1")
    h = np.asarray(h_theta(dims, alpha=alpha, beta=beta, kappa=kappa), dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        big = np.abs(h) > 1e100
        s = np.where(big, np.abs(h) * np.sqrt(1.0 + r / np.where(big, h, 1.0) ** 2),
                     np.sqrt(h * h + r))
        theta = np.where(h >= 0, s + h, r / (s - h))
        theta = np.where(np.isposinf(h), np.inf, np.where(np.isneginf(h), 0.0, theta))
    return _finish(theta)


# --------------------------------------------------------------------------- moments
def collisional_moment(p: int, q: int, r: int, dims: str, *, alpha, beta, kappa, theta):
    """Reduced collisional moment mu_pq^(r), thesis Eq. (coll_mom_IRHS_def), Maxwellian.

    Two-temperature Maxwellian with zero mean spin; p, q in {0, 2, 4, 6}, r in {0, 1, 2}.
    For disks (HD) c.w = 0 identically, so every r > 0 moment vanishes; odd r vanish for
    both geometries under the zero-mean-spin Maxwellian. mu_20 = d_t K_{d_t} xi_t* / 2.

    >>> collisional_moment(0, 0, 0, "HS", alpha=0.5, beta=0.0, kappa=0.4, theta=1.0)
    0.0
    """
    p, q, r = check_order("p", p, even=True), check_order("q", q, even=True), check_order("r", r)
    for name, value in (("p", p), ("q", q), ("r", r)):
        if value not in MOMENT_ORDERS[name]:
            raise ValueError(f"{name}={value} is outside the generated set; allowed values: "
                             f"{', '.join(map(str, MOMENT_ORDERS[name]))}")
    d = get_dims(dims)
    values = {n: check_param(n, v) for n, v in
              (("alpha", alpha), ("beta", beta), ("kappa", kappa), ("theta", theta))}
    module = _generated(f"moments_ma_{d.name.lower()}")
    func = getattr(module, f"mu_{p}_{q}_{r}", None)
    if func is None:
        raise ValueError(f"(p, q, r)=({p}, {q}, {r}) is outside the generated set for {d.name}; "
                         f"allowed: {', '.join(n[3:] for n in module.__all__)}")
    with np.errstate(divide="ignore", invalid="ignore"):
        return _finish(func(**values))


from kinetics_sym import numeric_tails  # noqa: E402,F401  (registers gamma_c, gamma_w, gamma_cw)
from kinetics_sym import numeric_sonine  # noqa: E402,F401  (registers the Sonine quantities)

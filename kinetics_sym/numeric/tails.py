"""Numeric tail exponents gamma_c, gamma_w, gamma_cw and divergent-cumulant warnings.

Registered in :data:`kinetics_sym.numeric.QUANTITIES` (``evaluate("gamma_w", "HD", ...)``,
``kinetics-sym eval gamma_w --dims HD --alpha .. --beta .. --kappa ..``). Evaluated by the
generated ``kinetics_sym/generated/tails.py`` (derivation: :mod:`kinetics_sym.derive.tails`):

* gamma_c  : density of |c| ~ exp(-gamma_c c),   gamma_c = d_t beta_1 / mu20,
* gamma_w  : density of |w| ~ w^(-gamma_w),      gamma_w = 1 + d_r K / mu02,
* gamma_cw : density of x = c^2 w^2 ~ x^(-gamma_cw), gamma_cw = 1 + K / (2 (mu20/d_t + mu02/d_r)),

with mu20 = d_t K xi_t*/2, mu02 = d_r K xi_r*/2 at the HCS (``approx="ma"``: MA rates at the MA
theta_HCS; ``approx="sonine"``: Sonine-linearised mu20 at the Sonine HCS state). The algebraic
tails make a_0q diverge for 2q >= gamma_w - 1 and a_jj for j >= gamma_cw - 1 (any a_pq
containing a divergent <w^2q> diverges too, see :func:`divergent_cumulants`);
:func:`warn_if_divergent` issues a :class:`DivergentCumulantWarning`; this module registers it
as the registry hook of every quantity tagged ``"cumulant"`` (``a<p><q>[_hcs]``), so
:func:`kinetics_sym.numeric.evaluate` runs it.

``tail_model="loss_gain"`` (gamma_w only; default ``"loss"``, the published loss-dominance form
above) keeps the gain of the large-spin collision map w1' ~ r w1 (:mod:`kinetics_sym.derive.
tails_gain`): gamma_w solves gamma_w - 1 = R (1 - E[r^(gamma_w - 1)]), R = K d_r/mu02
(:mod:`kinetics_sym.numeric.tails_gain`). It tends to 4 (HD), 17/4 (HS) for beta -> -1 with
theta_HCS -> inf; it is inf at beta = -1 exactly and at Pidduck, like the loss-only value.
gamma_cw has no gain-corrected form (the map of c^2 w^2 is not multiplicative).

Limits: Pidduck (alpha = beta = 1, no dissipation) gives +inf for all three (Maxwellian). For
beta -> -1 at alpha < 1 the HCS cooling rate zeta* -> 0 (theta ~ (1+beta)^-2 and
xi_r* ~ (1+beta)), so all three -> +inf like 1/(1+beta). At beta = -1 exactly (smooth particles)
the rotations are frozen: gamma_w = gamma_cw = inf, while the translational HCS is the IHS one and
gamma_c is the IHS value d_t beta_1/mu_2 with mu_2 = K (1 - alpha^2)/2 (MA) -- a singular limit,
like theta_HCS.
"""
from __future__ import annotations

import functools
import math
import re
import warnings

import numpy as np

from kinetics_sym.model import check_param, get_dims
from kinetics_sym.numeric import sonine
from kinetics_sym.numeric.ma import theta_hcs, xi_r, xi_t
from kinetics_sym.numeric.registry import (QUANTITIES, finish, generated, register_hook,
                                           register_quantity)
from kinetics_sym.numeric.tails_gain import solve_gain_balance

__all__ = [
    "TAIL_MODELS",
    "TAIL_NAMES",
    "DivergentCumulantWarning",
    "divergent_cumulants",
    "first_divergent_orders",
    "gamma_c",
    "gamma_cw",
    "gamma_w",
    "hcs_moments",
    "warn_if_divergent",
]

TAIL_NAMES = ("gamma_c", "gamma_w", "gamma_cw")
#: closures of the gamma_w balance: loss-term dominance (published, default) or loss + gain
TAIL_MODELS = ("loss", "loss_gain")
_CUMULANT = re.compile(r"a(\d)(\d)(?:_hcs)?")


class DivergentCumulantWarning(UserWarning):
    """A requested cumulant is infinite at these parameters because of an algebraic tail."""


def _K(d_t: int) -> float:
    return math.sqrt(2.0) * math.pi ** ((d_t - 1) / 2) / math.gamma(d_t / 2)


def hcs_moments(dims: str, approx: str = "ma", *, alpha, beta, kappa):
    """(mu20, mu02) at the HCS: d_t K xi_t*/2 and d_r K xi_r*/2.

    ``approx="ma"``: MA rates at the MA theta_HCS. ``approx="sonine"``: the Sonine-linearised
    mu20 (generated ``mu20_sonine_<dims>``) at the Sonine HCS state (theta, cumulants) of
    :func:`kinetics_sym.numeric.sonine.hcs_state`, and mu02 = d_r mu20/d_t (HCS balance).
    """
    d = get_dims(dims)
    a, b, k = (check_param(n, v) for n, v in (("alpha", alpha), ("beta", beta), ("kappa", kappa)))
    K = _K(d.d_t)
    if approx == "ma":
        th = np.asarray(theta_hcs(dims, alpha=a, beta=b, kappa=k), dtype=float)
        th_safe = np.where(np.isfinite(th) & (th > 0), th, 1.0)
        xt = np.asarray(xi_t(dims, alpha=a, beta=b, kappa=k, theta=th_safe), dtype=float)
        xr = np.asarray(xi_r(dims, alpha=a, beta=b, kappa=k, theta=th_safe), dtype=float)
        smooth = np.asarray(b) == -1.0
        xr = np.where(smooth, 0.0, xr)   # rotations frozen for smooth particles
        return d.d_t * K * xt / 2, d.d_r * K * xr / 2
    if approx == "sonine":
        m20 = np.vectorize(lambda x, y, z: _mu20_sonine_scalar(d.name, float(x), float(y),
                                                               float(z)),
                           otypes=[float])(*np.broadcast_arrays(a, b, k))
        m20 = float(m20) if np.ndim(m20) == 0 else m20
        m02 = np.where(np.asarray(b) == -1.0, 0.0, d.d_r * np.asarray(m20) / d.d_t)
        return m20, finish(m02)   # Sonine HCS: mu02/d_r = mu20/d_t; smooth: rotations frozen
    raise ValueError(f"approx={approx!r} is not allowed; allowed values: ma, sonine")


@functools.lru_cache(maxsize=4096)
def _mu20_sonine_scalar(dims: str, alpha: float, beta: float, kappa: float) -> float:
    """Sonine-linearised mu20 at the Sonine HCS state of :mod:`kinetics_sym.numeric.sonine`.

    Smooth particles (beta = -1) have no rough Sonine HCS: the MA (IHS) mu20 is returned, so that
    gamma_c is the IHS value there as in the MA; Pidduck gives 0.
    """
    if beta == -1.0 or (alpha == 1.0 and beta == 1.0):
        return float(hcs_moments(dims, "ma", alpha=alpha, beta=beta, kappa=kappa)[0])
    st = sonine.hcs_state(dims, alpha=alpha, beta=beta, kappa=kappa)
    names = sonine.cumulant_names(dims)
    func = getattr(generated("tails"), f"mu20_sonine_{dims}")
    return float(func(alpha, beta, kappa, st["theta"], *(st[n] for n in names)))


def _check_tail_model(name: str, tail_model: str) -> None:
    allowed = TAIL_MODELS if name == "gamma_w" else ("loss",)
    if tail_model not in allowed:
        extra = "" if name == "gamma_w" else " (only gamma_w has a gain-corrected form)"
        raise ValueError(f"tail_model={tail_model!r} is not allowed for {name}; allowed values: "
                         f"{', '.join(allowed)}{extra}")


def _gamma_w_gain(dims: str, approx: str, alpha, beta, kappa):
    """Gain-corrected gamma_w (thesis Article 5 tails; :mod:`kinetics_sym.numeric.tails_gain`)."""
    d = get_dims(dims)
    gen = generated("tails")
    m20, m02 = hcs_moments(dims, approx, alpha=alpha, beta=beta, kappa=kappa)
    b, k = (check_param(n, v) for n, v in (("beta", beta), ("kappa", kappa)))
    R = getattr(gen, f"gamma_w_loss_ratio_{d.name}")(mu20=m20, mu02=np.where(m02 > 0, m02, 1.0))
    eps = getattr(gen, f"spin_contraction_{d.name}")(beta=b, kappa=k)
    limit = float(getattr(gen, f"gamma_w_gain_quasi_smooth_{d.name}")(beta=0.0, kappa=1.0))
    R, eps, m02 = np.broadcast_arrays(np.asarray(R, dtype=float), np.asarray(eps, dtype=float),
                                      np.asarray(m02, dtype=float))
    finite = (m02 > 0) & np.isfinite(R) & (eps > 0)   # else frozen rotations or no dissipation
    out = np.full(R.shape, np.inf)
    if finite.any():
        out[finite] = solve_gain_balance(d.name, R[finite], eps[finite], limit)
    return finish(out)


def _gamma(name: str, dims: str, approx: str, alpha, beta, kappa, tail_model: str = "loss"):
    _check_tail_model(name, tail_model)
    if tail_model == "loss_gain":
        return _gamma_w_gain(dims, approx, alpha, beta, kappa)
    d = get_dims(dims)
    m20, m02 = hcs_moments(dims, approx, alpha=alpha, beta=beta, kappa=kappa)
    func = getattr(generated("tails"), f"{name}_mu_{d.name}")
    # an algebraic tail needs rotational dissipation (m02 > 0); smooth particles have frozen w
    needs = (m20 > 0) if name == "gamma_c" else (m02 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.asarray(func(mu20=np.where(m20 > 0, m20, 1.0), mu02=np.where(m02 > 0, m02, 1.0)),
                           dtype=float)
        value = np.where(needs, value, np.inf)
    return finish(value)


def _register(name: str, approx: str, text: str):
    optional = ("tail_model",) if name == "gamma_w" else ()

    @register_quantity(name, params=("alpha", "beta", "kappa"), optional=optional, approx=approx,
                       summary=text)
    def _func(dims, *, alpha, beta, kappa, tail_model="loss"):
        return _gamma(name, dims, approx, alpha, beta, kappa, tail_model)
    _func.__name__ = f"{name}_{approx}"
    return _func


_TEXT = {"gamma_c": "HCS translational tail rate gamma_c: density of |c| ~ exp(-gamma_c c)",
         "gamma_w": "HCS rotational tail exponent gamma_w: density of |w| ~ w^-gamma_w",
         "gamma_cw": "HCS joint tail exponent gamma_cw: density of c^2 w^2 ~ (c^2 w^2)^-gamma_cw"}
for _name in TAIL_NAMES:
    for _approx in ("ma", "sonine"):
        _register(_name, _approx, f"{_TEXT[_name]} ({_approx.upper()} HCS rates)")


def gamma_c(dims: str, approx: str = "ma", *, alpha, beta, kappa):
    """gamma_c at the HCS (see module docstring).

    >>> round(gamma_c("HD", alpha=0.9, beta=0.0, kappa=0.5), 4)
    7.6792
    """
    return _gamma("gamma_c", dims, approx, alpha, beta, kappa)


def gamma_w(dims: str, approx: str = "ma", *, alpha, beta, kappa, tail_model: str = "loss"):
    """gamma_w at the HCS: radial density of |w| ~ w^-gamma_w (thesis Article 5, tails).

    Parameters
    ----------
    dims : {"HD", "HS"}
    approx : {"ma", "sonine"}
        HCS rates used for mu20, mu02.
    alpha, beta, kappa : float or array_like
    tail_model : {"loss", "loss_gain"}
        ``"loss"`` (default): loss-term dominance, gamma_w = 1 + K d_r/mu02 (the published form).
        ``"loss_gain"``: keeps the gain of the large-spin map, root of
        gamma_w - 1 = R (1 - E[r^(gamma_w - 1)]) in (1, loss value].

    Returns
    -------
    float or ndarray
        inf where no algebraic tail is generated (Pidduck, beta = -1).

    >>> round(gamma_w("HD", alpha=0.9, beta=0.0, kappa=0.5), 4)
    10.6245
    >>> round(gamma_w("HS", alpha=0.9, beta=0.0, kappa=0.4, tail_model="loss_gain"), 3)
    9.497
    """
    return _gamma("gamma_w", dims, approx, alpha, beta, kappa, tail_model)


def gamma_cw(dims: str, approx: str = "ma", *, alpha, beta, kappa):
    """gamma_cw at the HCS: density of x = c^2 w^2 ~ x^-gamma_cw."""
    return _gamma("gamma_cw", dims, approx, alpha, beta, kappa)


def _scalar_gammas(dims, approx, alpha, beta, kappa, tail_model="loss"):
    _check_tail_model("gamma_w", tail_model)
    if approx not in ("ma", "sonine") or ("theta_hcs", approx) not in QUANTITIES:
        approx = "ma"
    try:
        gw = float(_gamma("gamma_w", dims, approx, alpha, beta, kappa, tail_model))
        gcw = float(_gamma("gamma_cw", dims, approx, alpha, beta, kappa))
    except ValueError:   # no Sonine HCS state at these parameters: MA exponents
        if approx == "ma":
            raise
        return _scalar_gammas(dims, "ma", alpha, beta, kappa, tail_model)
    return gw, gcw


def first_divergent_orders(dims: str, approx: str = "ma", *, alpha, beta, kappa,
                           tail_model: str = "loss"):
    """(q_min, j_min): smallest q >= 1 with 2q >= gamma_w - 1 and j >= 1 with j >= gamma_cw - 1.

    ``None`` for an infinite exponent (no algebraic tail). ``tail_model`` applies to gamma_w.
    """
    gw, gcw = _scalar_gammas(dims, approx, alpha, beta, kappa, tail_model)
    q = None if not math.isfinite(gw) else max(1, math.ceil((gw - 1) / 2 - 1e-12))
    j = None if not math.isfinite(gcw) else max(1, math.ceil(gcw - 1 - 1e-12))
    return q, j


def _diverges(p: int, q: int, gw: float, gcw: float) -> str | None:
    if q > 0 and 2 * q >= gw - 1:
        return f"<w^{2 * q}> diverges: 2q = {2 * q} >= gamma_w - 1 = {gw - 1:.4g}"
    if p == q and p > 0 and p >= gcw - 1:
        return f"<(c^2 w^2)^{p}> diverges: j = {p} >= gamma_cw - 1 = {gcw - 1:.4g}"
    return None


def divergent_cumulants(dims: str, alpha, beta, kappa, approx: str = "ma",
                        max_order: int = 6, tail_model: str = "loss") -> list[str]:
    """Names ``a<p><q>`` (p, q <= max_order, p + q >= 2) of the cumulants that diverge.

    a_pq diverges when 2q >= gamma_w - 1 (it contains <w^2q> with a non-zero coefficient; for
    p = 0 this is the thesis' a_0q statement) or, for p = q = j, when j >= gamma_cw - 1 (a_jj).
    The exponents are those of ``approx`` (falls back to MA when that approximation has no HCS
    rates). Empty at Pidduck and for smooth particles (no algebraic tails). ``tail_model``
    chooses the gamma_w closure (:func:`gamma_w`); gamma_cw is always the loss-only one.

    >>> divergent_cumulants("HD", 0.9, 0.0, 0.5)[:3]
    ['a05', 'a06', 'a15']
    """
    gw, gcw = _scalar_gammas(dims, approx, alpha, beta, kappa, tail_model)
    return [f"a{p}{q}" for p in range(max_order + 1) for q in range(max_order + 1)
            if p + q >= 2 and _diverges(p, q, gw, gcw)]


def warn_if_divergent(name: str, dims: str, approx: str = "ma", **params) -> bool:
    """Warn (:class:`DivergentCumulantWarning`) if cumulant ``name`` diverges; return True if so.

    ``name`` is ``a<p><q>`` or ``a<p><q>_hcs`` (e.g. ``a02_hcs``); other names (``a00_1_hcs``,
    ``a2_hcs``, non-cumulants) and calls without alpha, beta, kappa return False silently.
    Meant to be called by every numeric evaluator of a cumulant (``evaluate`` does it).

    ``approx`` is the approximation of the requested cumulant; the exponents used for the check
    are the MA ones unless ``tails_approx="sonine"`` is passed: they are cheap, and the Sonine
    exponents differ from them by < 4% over the validated range (docs/validation.md), which is
    below the accuracy of the loss-dominance estimate itself. ``tail_model="loss_gain"`` uses
    the gain-corrected gamma_w (lower, so more cumulants are flagged).
    """
    tails_approx = params.pop("tails_approx", "ma")
    tail_model = params.pop("tail_model", "loss")
    _check_tail_model("gamma_w", tail_model)
    m = _CUMULANT.fullmatch(str(name))
    if m is None or any(params.get(k) is None for k in ("alpha", "beta", "kappa")):
        return False
    p, q = int(m.group(1)), int(m.group(2))
    a, b, k = (np.asarray(params[n], dtype=float) for n in ("alpha", "beta", "kappa"))
    if a.ndim or b.ndim or k.ndim:   # arrays: warn if any point diverges
        pts = np.broadcast_arrays(a, b, k)
        reasons = [r for x, y, z in zip(*(np.ravel(t) for t in pts))
                   if (r := _diverges(p, q, *_scalar_gammas(dims, tails_approx, x, y, z,
                                                            tail_model)))]
        reason = reasons[0] if reasons else None
    else:
        reason = _diverges(p, q, *_scalar_gammas(dims, tails_approx, float(a), float(b),
                                                 float(k), tail_model))
    if reason is None:
        return False
    warnings.warn(f"{name} diverges for {dims} at alpha={params['alpha']}, "
                  f"beta={params['beta']}, kappa={params['kappa']}: {reason} "
                  "(algebraic high-velocity tail, " + ("loss-term dominance estimate)"
                                                       if tail_model == "loss" else
                                                       "gain-corrected gamma_w)"),
                  DivergentCumulantWarning, stacklevel=3)
    return True


def _divergence_hook(entry, dims, params):
    """Registry hook for every quantity tagged ``"cumulant"``: :func:`warn_if_divergent`."""
    warn_if_divergent(entry.name, dims, approx=entry.approx, **params)


register_hook("cumulant", _divergence_hook)

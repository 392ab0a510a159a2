"""High-velocity tails of the HCS marginal distributions from the dominance of the loss term.

Issue 3, item 4 (thesis Sec. Art. 5 summary, Eqs. HVT_IHS_KTGG, HCS_cond_IRHS). Derived here,
never typed in; the published gamma_c^IHS is only a test oracle.

Starting point: the HCS condition (thesis Eq. HCS_cond_IRHS), in the reduced variables
c = v/v_th, w = omega/omega_th and the time unit of the reduced operator I (no factor K):

    (mu20/d_t) d/dc . (c phi) + (mu02/d_r) d/dw . (w phi) = I[phi, phi] = gain - loss,
    loss(c, w) = phi(c, w) nu(c),   nu(c) = beta_1 <|c - c_2|>_{c_2},

with beta_1 = int_{sigma.g>0} dsigma (sigma . g_hat) (:func:`beta_1`).

Definitions (the densities whose tails are reported)
---------------------------------------------------
For a scalar variable y = Y(c, w) the marginal density *in y*, including the Jacobian, is

    P_y(y) = int dc dw delta(y - Y(c, w)) phi(c, w),

so that <f(Y)> = int dy f(y) P_y(y). We use
* y = |c|  : P_c(c) = Omega_{d_t} c^(d_t-1) phi_c(c)  ~  exp(-gamma_c c)   (times powers of c),
* y = |w|  : P_w(w) = Omega_{d_r} w^(d_r-1) phi_w(w)  ~  w^(-gamma_w),
* y = c^2 w^2 : P_cw(x)                               ~  x^(-gamma_cw),
with phi_c, phi_w the marginals of thesis Eq. (marginal_VDF). These are the variables of the DSMC
histograms (``hist_c``, ``hist_w``, ``hist_cw``), and with them the divergence statements of the
thesis hold literally: <w^(2q)> = int dw w^(2q) P_w diverges iff 2q - gamma_w >= -1, i.e.
a_0q diverges for 2q >= gamma_w - 1; <(c^2 w^2)^j> diverges (a_jj) for j >= gamma_cw - 1. (The
density of w in w-space, phi_w, decays as w^-(gamma_w + d_r - 1): the same exponent for disks.)
The exponential rate gamma_c does not depend on the choice.

Derivation (all steps done by SymPy below)
------------------------------------------
1. Drift. For Y homogeneous of degree n_c in c and n_w in w, the adjoint of the drift acting on
   a test function f(Y) is the Euler operator (mu20/d_t) c.grad_c f + (mu02/d_r) w.grad_w f =
   D_Y Y f'(Y) with D_Y = n_c mu20/d_t + n_w mu02/d_r (:func:`drift_coefficient`). Integrating by
   parts, the drift term of the equation for P_y is D_Y d/dy [y P_y(y)].
2. Loss. Integrating the loss over everything but y gives <nu>_{y} P_y. For large |c|,
   <|c - c_2|> = |c| (1 + O(|c|^-2)) for any isotropic phi with finite <c^2>, so nu ~ beta_1 |c|.
   For large |w| at typical c (and for large c^2 w^2, reached through the algebraic w tail rather
   than the exponential c tail), the loss rate is the mean collision frequency of a typical
   particle, approximated by its Maxwellian value beta_1 <<c_12>>_M (:func:`mean_loss_rate`), which
   equals K_{d_t} (derived twice: engine Gaussian route and direct integral).
3. The gain term is neglected (standard loss-dominance assumption; exact for the exponential c
   tail, an approximation for the scale-free w and c^2 w^2 tails, where the gain is of the same
   order in principle -- the thesis' "after certain approximations").
4. The asymptotic balance D_Y (y P)' = -nu(y) P is solved by ``dsolve`` and the exponent read off:
   gamma_c = beta_1 d_t/mu20, gamma_w = 1 + K d_r/mu02, gamma_cw = 1 + K/(2 (mu20/d_t + mu02/d_r)).
5. HCS values: mu20 = d_t K xi_t*/2 and mu02 = d_r K xi_r*/2 with the MA production rates at X = 0
   (:func:`gammas_ma`); at the HCS xi_t* = xi_r* = zeta*, so gamma_w = 1 + 2/zeta* and
   gamma_cw = 1 + 1/(2 zeta*) (in the MA, and with any other HCS rates).
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.gaussian import half_line_moment
from kinetics_sym.symbols import K_dt, Omega_dt, X, c_sq, d_r, d_t, w_sq

__all__ = [
    "DEFINITIONS",
    "beta_1",
    "drift_coefficient",
    "gammas_in_mu",
    "gammas_ma",
    "mean_loss_rate",
    "mean_loss_rate_direct",
    "mu02",
    "mu20",
    "mu20_sonine",
    "sonine_args",
    "tail_balance",
    "tail_dims",
    "tail_exponents",
    "y",
]

#: HCS collisional moments mu_20^(0) and mu_02^(0) (thesis Eq. coll_mom_IRHS_def).
mu20 = sp.Symbol("mu20", positive=True)
mu02 = sp.Symbol("mu02", positive=True)
#: generic marginal variable
y = sp.Symbol("y", positive=True)

DEFINITIONS = {
    "gamma_c": "P_c(c) = density of |c| ~ exp(-gamma_c c) for c >> 1 (same rate for phi_c(c))",
    "gamma_w": "P_w(w) = density of |w| ~ w^(-gamma_w); a_0q diverges iff 2q >= gamma_w - 1",
    "gamma_cw": "P_cw(x) = density of x = c^2 w^2 ~ x^(-gamma_cw); a_jj diverges iff "
                "j >= gamma_cw - 1",
}


def beta_1(dt=d_t):
    """beta_1 = int_{sigma.g_hat > 0} dsigma (sigma.g_hat) in dt dimensions, integrated by SymPy.

    With theta the angle to g_hat: Omega_{dt-1} int_0^{pi/2} cos(theta) sin(theta)^(dt-2),
    substituting u = sin(theta): Omega_{dt-1} int_0^1 u^(dt-2) du.
    """
    u = sp.Symbol("u", positive=True)
    n = sp.Symbol("n", positive=True)   # n = dt - 1 > 0
    omega_lower = (2 * sp.pi ** ((d_t - 1) / 2) / sp.gamma((d_t - 1) / 2)).subs(d_t, dt)
    integral = sp.integrate(u ** (n - 1), (u, 0, 1), conds="none").subs(n, dt - 1)
    return sp.gammasimp(sp.simplify(omega_lower * integral))


def mean_loss_rate(dt=d_t):
    """Maxwellian mean collision frequency beta_1 <<c_12>>, engine route.

    sigma-hat -> e_1 by isotropy (as in the collisional-moment engine): the loss rate is
    int dsigma <<Theta(g.sigma) g.sigma>> = Omega_{dt} E[Theta(g_1) g_1] with g = c_12 ~ N(0, 1)
    per component (c_i ~ N(0, 1/2) for phi_M = pi^(-dt/2) exp(-c^2)), and E[Theta(g_1) g_1] is the
    engine's :func:`~kinetics_sym.derive.gaussian.half_line_moment` (1).
    """
    rational, has_rt = half_line_moment(1)
    value = sp.Rational(rational.numerator, rational.denominator)
    if has_rt:
        value /= sp.sqrt(2 * sp.pi)
    return sp.gammasimp(sp.simplify(Omega_dt.subs(d_t, dt) * value))


def mean_loss_rate_direct(dt=d_t):
    """Second route: beta_1 times <|g|> for g ~ N(0, I_dt), as a radial integral by SymPy."""
    r = sp.Symbol("r", positive=True)
    num = sp.integrate(r ** dt * sp.exp(-r**2 / 2), (r, 0, sp.oo), conds="none")
    den = sp.integrate(r ** (dt - 1) * sp.exp(-r**2 / 2), (r, 0, sp.oo), conds="none")
    return sp.gammasimp(sp.simplify(beta_1(dt) * num / den))


def drift_coefficient(n_c: int, n_w: int, dt=d_t, dr=d_r):
    """D_Y of the drift for Y = (c^2)^(n_c/2) (w^2)^(n_w/2): Euler operator on f(Y) = D_Y Y f'(Y).

    c.grad_c g(c^2) = 2 c^2 g'(c^2) in any dimension, so the Euler operators act on c_sq, w_sq.
    Tested on the Mellin family f(Y) = Y^m (symbolic m), for which Y f'(Y) = m Y^m.
    """
    m = sp.Symbol("m", positive=True)
    Y = c_sq ** sp.Rational(n_c, 2) * w_sq ** sp.Rational(n_w, 2)
    fy = Y ** m
    euler = (mu20 / dt) * 2 * c_sq * sp.diff(fy, c_sq) + (mu02 / dr) * 2 * w_sq * sp.diff(fy, w_sq)
    coeff = sp.simplify(sp.powsimp(sp.expand_power_base(euler / (m * fy), force=True), force=True))
    if coeff.free_symbols & {c_sq, w_sq}:
        raise RuntimeError(f"drift of Y={Y} is not of Euler form: {coeff}")
    return coeff


def tail_balance(D, loss):
    """Solve D (y P)' = -loss(y) P; return P(y) (up to the constant)."""
    P = sp.Function("P")
    sol = sp.dsolve(sp.Eq(D * sp.diff(y * P(y), y), -loss * P(y)), P(y))
    return sp.simplify(sol.rhs.subs({s: 1 for s in sol.rhs.free_symbols if s.name == "C1"}))


def _exponential_rate(P):
    return sp.simplify(sp.limit(-sp.diff(sp.log(P), y), y, sp.oo))


def _power_exponent(P):
    return sp.simplify(sp.limit(-y * sp.diff(sp.log(P), y), y, sp.oo))


@disk_cached
def tail_exponents(dims: str = "general") -> dict:
    """gamma_c, gamma_w, gamma_cw in terms of mu20, mu02 (and d_t, d_r for "general")."""
    dt, dr = tail_dims(dims)
    b1 = beta_1(dt)
    K = mean_loss_rate(dt)
    P_c = tail_balance(drift_coefficient(1, 0, dt, dr), b1 * y)
    P_w = tail_balance(drift_coefficient(0, 1, dt, dr), K)
    P_cw = tail_balance(drift_coefficient(2, 2, dt, dr), K)
    gamma_w, gamma_cw = _power_exponent(P_w), _power_exponent(P_cw)
    return {"gamma_c": sp.gammasimp(_exponential_rate(P_c)),
            "gamma_w": 1 + sp.gammasimp(sp.factor(gamma_w - 1)),
            "gamma_cw": 1 + sp.gammasimp(sp.factor(gamma_cw - 1))}


def tail_dims(dims: str):
    """(d_t, d_r) of ``dims``: symbols for "general", integers for "HD" and "HS"."""
    if dims == "general":
        return d_t, d_r
    if dims == "HD":
        return sp.Integer(2), sp.Integer(1)
    if dims == "HS":
        return sp.Integer(3), sp.Integer(3)
    raise ValueError(f"dims={dims!r} is not allowed; allowed values: general, HD, HS")


def gammas_in_mu(dims: str) -> dict:
    """Alias of :func:`tail_exponents` (functions of mu20, mu02)."""
    return tail_exponents(dims)


@disk_cached
def gammas_ma(dims: str = "general") -> dict:
    """Tail exponents with the MA rates: mu20 = d_t K xi_t*/2, mu02 = d_r K xi_r*/2, X = 0.

    Functions of (alpha, beta, kappa, theta); evaluate them at theta = theta_HCS.
    """
    from kinetics_sym.derive.production import production_rates_ma

    dt, dr = tail_dims(dims)
    rates = production_rates_ma(dims)
    K = K_dt.subs(d_t, dt)
    subs = {mu20: dt * K * rates["xi_t"].subs(X, 0) / 2,
            mu02: dr * K * rates["xi_r"].subs(X, 0) / 2}
    out = {}
    for name, expr in tail_exponents(dims).items():
        out[name] = sp.factor(sp.cancel(sp.together(expr.subs(subs))))
    return out


def mu20_sonine(dims: str):
    """mu20 linearised in the Sonine cumulants (first non-trivial truncation of issue item 3).

    mu20 = M + sum_c (d mu20/d a_c) a_c from :func:`kinetics_sym.derive.rough_sonine.
    linearised_moments`; a function of (alpha, beta, kappa, theta, a20, a02, a11[, a00_1]). At
    the Sonine HCS mu02/d_r = mu20/d_t (theta balance), so the Sonine tail exponents follow from
    this one moment.
    """
    from kinetics_sym.derive.rough_sonine import linearised_moments
    from kinetics_sym.derive.sonine import rough_cumulants

    terms = linearised_moments(dims)["mu_2_0_0"]
    cums = rough_cumulants(dims)
    return terms["M"] + sp.Add(*[terms[name] * sym for name, (sym, _) in cums.items()])


def sonine_args(dims: str) -> tuple:
    """Arguments of the generated ``mu20_sonine_<dims>``."""
    from kinetics_sym.derive.sonine import rough_cumulants
    from kinetics_sym.symbols import alpha, beta, kappa, theta

    return (alpha, beta, kappa, theta) + tuple(sym for sym, _ in rough_cumulants(dims).values())

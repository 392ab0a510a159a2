"""Collisional integrals as two-body averages, thesis Table "EPR_2body" (derived).

Stage 2a of the pipeline: for an arbitrary distribution phi, the sigma-integral of
I[psi] = <<int_+ dsigma (c12.sigma) (B - 1) psi>> is done in closed form, leaving two-body averages
<<...>> over (c1, c2, w1, w2). With g = c12, W = W12 = (w1+w2)/2 and s = (theta/kappa)^(1/2):

    q = abar (sigma.g) sigma + bbar [g - (sigma.g) sigma - 2 s sigma x W],
    Delta c1 = -q,  Delta w1 = -(kappa theta)^(-1/2) sigma x q,
    sigma x (sigma x W) = -P_c W,  P_c W = W - m (sigma.W) sigma,  m = d_r - d_t + 1,

(m = 0 for disks, whose spin is normal to the plane; m = 1 for spheres). Every sigma-dependence is
a product of factors sigma.v (triple products a.(sigma x b) = sigma.(b x a)), integrated with

    int_+ (sigma.g^)^k = beta_k = pi^((d-1)/2) Gamma((k+1)/2) / Gamma((k+d)/2),
    int_+ (sigma.g^)^k sigma = beta_{k+1} g^,
    int_+ (sigma.g^)^k sigma sigma = A_k g^ g^ + B_k 1,  B_k = (beta_k - beta_{k+2})/(d-1),
                                                        A_k = beta_{k+2} - B_k.

Results are divided by I_0 = beta_3 = pi^((d_t-1)/2)/Gamma((d_t+3)/2) (see docs/discrepancies.md
for the printed caption). Vector results are given as the coefficient of a probe vector e.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.symbols import d_r, d_t, kappa, theta

__all__ = ["VECTORS", "dot_symbol", "triple_symbol", "vector_symbol", "beta_k", "ABAR", "BBAR",
           "sigma_integral", "epr_two_body_table", "I_0", "g_mag", "two_body_monomials",
           "to_physical"]

#: reduced coefficients of restitution kept as symbols in the table, as the thesis writes it
ABAR = sp.Symbol(r"\bar{\alpha}", positive=True)
BBAR = sp.Symbol(r"\bar{\beta}", nonnegative=True)

#: name -> LaTeX of the vectors that appear: g = c12, W = W12
VECTORS = {"g": r"\mathbf{c}_{12}", "c1": r"\mathbf{c}_{1}", "W": r"\mathbf{W}_{12}",
           "w1": r"\mathbf{w}_{1}", "e": r"\mathbf{e}"}
_ORDER = list(VECTORS)
g_mag = sp.Symbol("c_{12}", positive=True)
_m = d_r - d_t + 1


def beta_k(k):
    """beta_k = int_+ dsigma (sigma.g^)^k in d_t dimensions."""
    return sp.pi ** ((d_t - 1) / 2) * sp.gamma(sp.Rational(k + 1, 2)) / sp.gamma((k + d_t) / 2)


I_0 = beta_k(3)


@lru_cache(maxsize=None)
def dot_symbol(a: str, b: str):
    """Symbol for the scalar product a.b (canonical order; g.g is c12^2)."""
    if a == b == "g":
        return g_mag**2
    a, b = sorted((a, b), key=_ORDER.index)
    if a == b:
        return sp.Symbol(f"{VECTORS[a]}^2", real=True)
    return sp.Symbol(rf"({VECTORS[a]}\cdot {VECTORS[b]})", real=True)


def triple_symbol(a: str, b: str, c: str):
    """a.(b x c) as a signed canonical symbol (zero if two arguments coincide)."""
    if len({a, b, c}) < 3:
        return sp.Integer(0)
    args = [a, b, c]
    perm = sorted(range(3), key=lambda i: _ORDER.index(args[i]))
    sign = 1 if perm in ([0, 1, 2], [1, 2, 0], [2, 0, 1]) else -1
    x, y, z = (args[i] for i in perm)
    return sign * sp.Symbol(rf"(({VECTORS[x]}\times {VECTORS[y]})\cdot {VECTORS[z]})", real=True)


def vector_symbol(text: str):
    """A vector-valued two-body quantity, e.g. c12 c12 or c12 x W12 (coefficient of e)."""
    return sp.Symbol(text, real=True)


def _sf(*v):
    """sigma-factor symbol: _sf('g') = sigma.g, _sf('W', 'c1') = sigma.(W x c1)."""
    return sp.Symbol("S|" + "x".join(v), commutative=True)


def _parse(sym):
    return tuple(sym.name[2:].split("x"))


def sigma_integral(expr):
    """int_+ dsigma of a polynomial in sigma-factors that contains (sigma.g) at least once."""
    sg = _sf("g")
    expr = sp.expand(expr)
    out = sp.Integer(0)
    for term in sp.Add.make_args(expr):
        k = sp.degree(term, sg)
        rest = term / sg**k
        factors = [f for f in rest.free_symbols if f.name.startswith("S|")]
        coeff = rest
        vecs = []
        for f in factors:
            e = sp.degree(rest, f)
            coeff = coeff / f**e
            vecs += [_parse(f)] * e
        coeff *= g_mag**k
        if not vecs:
            out += coeff * beta_k(k)
        elif len(vecs) == 1:
            out += coeff * beta_k(k + 1) * _hat_dot(vecs[0])
        elif len(vecs) == 2:
            a, b = vecs
            bk = (beta_k(k) - beta_k(k + 2)) / (d_t - 1)
            ak = beta_k(k + 2) - bk
            out += coeff * (ak * _hat_dot(a) * _hat_dot(b) + bk * _pair_dot(a, b))
        else:
            raise NotImplementedError("more than two sigma factors besides sigma.g")
    return out


def _hat_dot(v):
    """g^.v for a plain vector or g^.(b x c)."""
    if len(v) == 1:
        return dot_symbol("g", v[0]) / g_mag
    return triple_symbol("g", *v) / g_mag


def _pair_dot(a, b):
    if len(a) == 1 and len(b) == 1:
        return dot_symbol(a[0], b[0])
    raise NotImplementedError("scalar product of cross products")


def _delta_integrands():
    """(sigma.g) Delta psi for each psi of Table EPR_2body, in sigma-factor symbols."""
    ab, bb = ABAR, BBAR
    s, t = sp.sqrt(theta / kappa), 1 / sp.sqrt(kappa * theta)
    sg, sW, sc1, sw1, se = (_sf(v) for v in ("g", "W", "c1", "w1", "e"))
    g2, W2 = dot_symbol("g", "g"), dot_symbol("W", "W")
    # c1.q, q.q, e.q
    c1q = ab * sg * sc1 + bb * (dot_symbol("g", "c1") - sg * sc1 - 2 * s * _sf("W", "c1"))
    gq = ab * sg**2 + bb * (g2 - sg**2)             # g.(sigma x W) = 0 on the g-term
    qq = ab**2 * sg**2 + bb**2 * (g2 - sg**2 - 4 * s * _sf("W", "g")
                                  + 4 * s**2 * (W2 - _m * sW**2))
    eq = ab * sg * se + bb * (dot_symbol("g", "e") - sg * se - 2 * s * _sf("W", "e"))
    # sigma x q = bbar [sigma x g + 2 s P_c W]
    w1sq = bb * (_sf("g", "w1") + 2 * s * (dot_symbol("w1", "W") - _m * sw1 * sW))
    sqsq = bb**2 * (g2 - sg**2 + 4 * s * _sf("g", "W") + 4 * s**2 * (W2 - _m * sW**2))
    esq = bb * (_sf("g", "e") + 2 * s * (dot_symbol("e", "W") - _m * se * sW))
    wsq_w = 2 * s * bb * (W2 - _m * sW**2) + bb * _sf("g", "W")   # W.(sigma x q)
    table = {
        "c1": -eq,
        "w1": -t * esq,
        "c1^2": -2 * c1q + qq,
        "w1^2": -2 * t * w1sq + t**2 * sqsq,
        "(c1^2+c2^2)/2": -gq + qq,
        "(w1^2+w2^2)/2": -2 * t * wsq_w + t**2 * sqsq,
    }
    return {k: sg * v for k, v in table.items()}


def _extract_vector(expr):
    """Replace e-linear scalars by vector quantities (the coefficient of the probe e)."""
    rep = {dot_symbol("g", "e"): vector_symbol(r"\mathbf{c}_{12}"),
           dot_symbol("e", "W"): vector_symbol(r"\mathbf{W}_{12}"),
           triple_symbol("g", "W", "e"): vector_symbol(r"\mathbf{c}_{12}\times\mathbf{W}_{12}"),
           triple_symbol("g", "g", "e"): 0}
    return sp.expand(expr).xreplace(rep)


@disk_cached
def epr_two_body_table() -> dict:
    """Derived Table EPR_2body: I[psi]/I_0 as integrands of two-body averages.

    Returns
    -------
    dict
        psi -> expression in two-body-average symbols (c_{12}, scalar and triple products of
        c12, c1, W12, w1; vector entries as vector symbols), with d_t and m = d_r - d_t + 1 kept
        general. Each monomial stands for its two-body average <<...>>.
    """
    out = {}
    for key, integrand in _delta_integrands().items():
        value = sp.expand(sigma_integral(integrand) / I_0)
        if key in ("c1", "w1"):
            value = _extract_vector(value)
        out[key] = sp.Add(*[sp.factor(sp.gammasimp(sp.expand_func(c))) * m
                            for m, c in two_body_monomials(value).items()])
    return out


def two_body_monomials(expr) -> dict:
    """Split an expression into {two-body monomial: coefficient}.

    A two-body monomial is a product of c_12 powers, scalar/triple products and vector symbols;
    the coefficient holds the parameters (abar, bbar, kappa, theta, d_t, d_r).
    """
    params = {ABAR, BBAR, kappa, theta, d_t, d_r}
    out: dict = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        coeff, mono = sp.Integer(1), sp.Integer(1)
        for f in sp.Mul.make_args(term):
            if f.free_symbols and not (f.free_symbols & params):
                mono *= f
            else:
                coeff *= f
        out[mono] = out.get(mono, 0) + coeff
    return {m: c for m, c in out.items() if c != 0}


def to_physical(expr, dims: str):
    """Specialise a table entry to disks or spheres (d_t, d_r; spin normal to the disk plane)."""
    if dims == "HS":
        return expr.subs({d_t: 3, d_r: 3})
    zero = {dot_symbol(a, b): 0 for a in ("g", "c1", "e") for b in ("W", "w1")}
    return expr.subs({d_t: 2, d_r: 1}).xreplace(zero)

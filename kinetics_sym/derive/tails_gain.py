"""Gain-corrected rotational tail exponent gamma_w: the large-spin collision map.

Thesis Article 5 (high-velocity tails; Sec. Art. 5 summary, Eq. HCS_cond_IRHS). The published
exponent gamma_w = 1 + K d_r/mu02 (:mod:`kinetics_sym.derive.tails`, the default) neglects the
gain term ("derived after certain approximations"). Here the gain is kept to leading order in
|w|, which turns it into an implicit equation. Every step is done by SymPy below.

1. Large-spin map (:func:`large_spin_map`). The direct rules
   (:func:`~kinetics_sym.derive.collision_rules.direct_collision`) are linear in w1, so with
   w1 = W n (|n| = 1) one has exactly w1' = W A + B with B independent of W. With psi the angle
   between n and sigma, A = n - (bbar/kappa) n_perp (n_perp = n - (sigma.n) sigma) and

       |w1'|/|w1| -> r,   r^2 = cos^2 psi + lambda^2 sin^2 psi,
       lambda = 1 - bbar/kappa = 1 - (1 + beta)/(2 (1 + kappa)),   kappa/(1+kappa) <= lambda <= 1.

   HD: w is normal to the plane that contains sigma (psi = pi/2), so r = lambda. HS: sigma = e_1
   (isotropy, as in the moment engine) and n at angle psi. General (d_t, d_r): -(sigma x)^2 is
   the projector P on the d_t - 1 rotational components that the cross product couples to the
   transverse directions (the ARCHITECTURE split), A = n - (bbar/kappa) P n, and
   r^2 = 1 - (1 - lambda^2) u with u = |P n|^2 (HD: u = 1; HS: u = sin^2 psi).
2. Law of sigma. At typical c the collision rate of a particle with large |w| depends on c12
   only (kernel Theta(sigma.c12) sigma.c12), so the sigma of its collisions does not depend on
   w1; for isotropic c12 it is isotropic relative to n: u ~ Beta((d_t-1)/2, (d_r-d_t+1)/2)
   (HS: x = |cos psi| uniform on [0, 1]).
3. Gain (:func:`gain_average`). For a scale-free tail P_w(w) ~ A w^-gamma (density of |w|,
   Jacobian included) the gain at large w is K int dw' P_w(w') E[delta(w - r w')] =
   K E[r^-1 P_w(w/r)] = K G(gamma) P_w(w) with G(gamma) = E[r^(gamma-1)]
   = 2F1(-(gamma-1)/2, (d_t-1)/2; d_r/2; 1 - lambda^2): HD lambda^(gamma-1),
   HS 2F1(-(gamma-1)/2, 1; 3/2; 1 - lambda^2) (explicit integral, Pfaff-transformed).
4. Balance (:func:`gain_balance`): (mu02/d_r)(gamma - 1) = K (1 - G(gamma)). G = 0 gives the
   loss-only result. gamma = 1 is always a (trivial) root; F(gamma) = lhs - rhs is convex, so a
   root in (1, gamma_loss] exists iff R E[-ln r] > 1 with R = K d_r/mu02 (:func:`log_moment`).
5. Quasi-smooth limit (:func:`quasi_smooth_limit`). For beta -> -1 at theta -> inf both sides
   vanish like 1 + beta and the root tends to 3 + E[u]/E[u^2] = 3 + (d_r+2)/(d_t+1): 4 (HD),
   17/4 (HS), independent of alpha and kappa (the loss-only value diverges).

Caveats. (i) A collision with large w1_perp also kicks the particle translationally,
|Delta c| ~ bbar (theta/kappa)^(1/2) w sin psi (reduced units), after which it collides faster
than K; this is neglected, so the result is an intermediate asymptotic for
w << kappa^(1/2)/(bbar theta^(1/2)), not a proof. Near beta = -1 bbar theta^(1/2) stays finite,
so the kick is never negligible there. (ii) gamma_cw is not corrected: the same collision maps
x = c^2 w^2 to x' ~ bbar^2 (theta/kappa) sin^2 psi r^2 w^4, not to a multiple of x, so the gain
of the x tail is not E[...] P_cw(x) but needs the joint (c, w) tail and the speed-dependent
rate of the kicked particle.
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.collision_rules import direct_collision
from kinetics_sym.derive.tails import gammas_ma, mean_loss_rate, mu02, tail_dims
from kinetics_sym.symbols import beta, d_r, d_t, kappa, theta

__all__ = [
    "W",
    "gain_average",
    "gain_average_general",
    "gain_balance",
    "gamma",
    "lam",
    "large_spin_map",
    "log_moment",
    "loss_only_root",
    "p",
    "psi",
    "quasi_smooth_limit",
    "spin_contraction",
    "spin_fraction_moments",
    "spin_lambda",
]

#: |w1| (the large parameter), angle between w1 and sigma, p = gamma - 1, the exponent, lambda
W = sp.Symbol("W", positive=True)
psi = sp.Symbol("psi", positive=True)
p = sp.Symbol("p", positive=True)
gamma = sp.Symbol("gamma", positive=True)
lam = sp.Symbol("lambda", positive=True)


@disk_cached
def large_spin_map(dims: str) -> dict:
    """Leading order in |w1| of w1' from the direct rules: ``{"A_i", "B_i", "r_sq", "lambda"}``.

    ``A_i`` = d w1'_i/dW (w1 = W n), ``B_i`` = w1'_i at W = 0 (the O(1) rest; w1' is linear in
    W, which is checked), ``r_sq`` = |A|^2 as a function of psi, ``lambda`` = the contraction of
    the components of w1 normal to sigma. Thesis Eq. coll_rules_IRHS (Article 5).
    """
    sym = sp.symbols("v1x v1y v1z v2x v2y v2z w2x w2y w2z", real=True)
    if dims == "HD":   # in-plane v and sigma (any in-plane angle), w along z
        phi = sp.Symbol("phi", real=True)
        s = [sp.cos(phi), sp.sin(phi), 0]
        v1, v2, w2 = [sym[0], sym[1], 0], [sym[3], sym[4], 0], [0, 0, sym[8]]
        n = [0, 0, 1]
    elif dims == "HS":  # sigma = e_1 by isotropy; n at angle psi to sigma
        s = [1, 0, 0]
        v1, v2, w2 = list(sym[0:3]), list(sym[3:6]), list(sym[6:9])
        n = [sp.cos(psi), sp.sin(psi), 0]
    else:
        raise ValueError(f"dims={dims!r} is not allowed; allowed values: HD, HS")
    w1p = direct_collision(v1, v2, [W * c for c in n], w2, s)[2]
    out = {}
    for i, comp in zip("xyz", w1p):
        comp = sp.expand(comp)
        if sp.diff(comp, W, 2) != 0:
            raise RuntimeError("w1' is not linear in w1")
        out[f"A_{i}"] = sp.factor(sp.trigsimp(sp.diff(comp, W)))
        out[f"B_{i}"] = sp.factor(sp.trigsimp(comp.subs(W, 0)))
    r_sq = sp.expand(sp.trigsimp(sum(out[f"A_{i}"] ** 2 for i in "xyz")))
    out["r_sq"] = sp.collect(r_sq, [sp.cos(psi) ** 2, sp.sin(psi) ** 2], sp.factor)
    # lambda: the factor multiplying the normal component of n
    normal = out["A_z"] if dims == "HD" else out["A_y"] / sp.sin(psi)
    out["lambda"] = sp.factor(sp.cancel(normal))
    return out


def spin_lambda(dims: str = "HS"):
    """lambda = 1 - bbar/kappa of the large-spin map (:func:`large_spin_map`)."""
    return large_spin_map(dims)["lambda"]


def spin_contraction(dims: str = "HS"):
    """1 - lambda = bbar/kappa = (1 + beta)/(2 (1 + kappa)), accurate near beta = -1."""
    return sp.factor(sp.cancel(1 - spin_lambda(dims)))


def spin_fraction_moments(dims: str = "general") -> tuple:
    """(E[u], E[u^2]) of the coupled fraction u = |P n|^2 ~ Beta((d_t-1)/2, (d_r-d_t+1)/2)."""
    dt, dr = tail_dims(dims)
    b, bc = (dt - 1) / sp.Integer(2), dr / sp.Integer(2)
    return sp.factor(b / bc), sp.factor(b * (b + 1) / (bc * (bc + 1)))


@disk_cached
def gain_average_general() -> sp.Expr:
    """G = E[r^p] = E[(1 - z u)^(p/2)], z = 1 - lambda^2, for general (d_t, d_r), as a 2F1.

    The Beta moments E[u^n] are integrated by SymPy (symbolic n); their term ratio
    (b + n)/(b + c + n) with b = (d_t-1)/2, b + c = d_r/2 identifies the binomial series
    sum_n (-p/2)_n/n! z^n E[u^n] as 2F1(-p/2, b; b + c; z).
    """
    u = sp.Symbol("u", positive=True)
    n = sp.Symbol("n", integer=True, nonnegative=True)
    b, c = sp.symbols("b c", positive=True)
    moment = sp.integrate(u ** (n + b - 1) * (1 - u) ** (c - 1), (u, 0, 1), conds="none",
                          meijerg=True) / sp.beta(b, c)
    ratio = sp.factor(sp.gammasimp(sp.expand_func(moment.subs(n, n + 1) / moment)))
    if sp.cancel(ratio - (b + n) / (b + c + n)) != 0:
        raise RuntimeError(f"unexpected Beta-moment ratio {ratio}")
    b_val, bc_val = (d_t - 1) / 2, d_r / 2
    return sp.hyper([-p / 2, b_val], [bc_val], 1 - lam ** 2)


def _pfaff(h: sp.hyper) -> sp.Expr:
    """Pfaff: 2F1(a, b; c; w) = (1 - w)^(-a) 2F1(a, c - b; c; w/(w - 1)), a the p-dependent one."""
    (a, b), (c,), w = sorted(h.ap, key=lambda t: not t.has(p)), h.bq, h.argument
    return (1 - w) ** (-a) * sp.hyper([a, c - b], [c], sp.cancel(w / (w - 1)))


@disk_cached
def gain_average(dims: str) -> sp.Expr:
    """G(p) = E[r^p], p = gamma - 1, in explicit coordinates (HD, HS); thesis Article 5 tails.

    HD: r = lambda, G = lambda^p. HS: G = int_0^1 (x^2 + lambda^2 (1 - x^2))^(p/2) dx,
    integrated by SymPy with a^2 = lambda^2 and b = 1 - lambda^2 as independent positive
    symbols, then Pfaff-transformed to 2F1(-p/2, 1; 3/2; 1 - lambda^2) (which is
    :func:`gain_average_general` at d_t = d_r = 3).
    """
    r_sq, lam_expr = large_spin_map(dims)["r_sq"], spin_lambda(dims)
    if dims == "HD":
        if sp.cancel(r_sq - lam_expr ** 2) != 0:
            raise RuntimeError(f"HD large-spin ratio is not lambda: {r_sq}")
        return lam ** p
    x, a, b = sp.symbols("x a b", positive=True)
    form = sp.cos(psi) ** 2 + lam_expr ** 2 * sp.sin(psi) ** 2
    if sp.simplify(r_sq - form) != 0:
        raise RuntimeError(f"HS large-spin ratio has an unexpected form: {r_sq}")
    # x = cos(psi): r^2 = lambda^2 + (1 - lambda^2) x^2 = a^2 + b x^2
    raw = sp.integrate((a ** 2 + b * x ** 2) ** (p / 2), (x, 0, 1), conds="none")
    raw = raw.subs(sp.exp_polar(sp.I * sp.pi), -1)   # argument -b/a^2 < 0: principal branch
    hyp = next(iter(raw.atoms(sp.hyper)))
    out = raw.subs(hyp, _pfaff(hyp)).subs({b: 1 - lam ** 2, a: lam})
    out = sp.powsimp(sp.powdenest(sp.simplify(out), force=True), force=True)
    return out.replace(lambda e: isinstance(e, sp.hyper),
                       lambda e: sp.hyper(e.ap, e.bq, sp.expand(e.argument)))


def log_moment(dims: str) -> sp.Expr:
    """E[-ln r] = -dG/dp at p = 0: HD -ln(lambda); HS 1 - lambda acos(lambda)/(1 - lambda^2)^(1/2).

    For HS the integral int_0^1 ln(a^2 + b x^2) dx is taken with independent positive a, b
    (with lambda and 1 - lambda^2 SymPy 1.14 drops the arctangent term and returns -2).
    """
    if dims == "HD":
        return -sp.log(lam)
    x, a, b = sp.symbols("x a b", positive=True)
    val = sp.integrate(sp.log(a ** 2 + b * x ** 2), (x, 0, 1))
    val = -val.subs({b: 1 - lam ** 2, a: lam}) / 2
    return sp.simplify(val.rewrite(sp.acos)) if val.has(sp.atan) else sp.simplify(val)


def gain_balance(dims: str):
    """F(gamma) = (mu02/d_r)(gamma - 1) - K (1 - G(gamma)); its root > 1 is gamma_w (gain)."""
    dt, dr = tail_dims(dims)
    G = gain_average_general() if dims == "general" else gain_average(dims)
    if dims == "general":
        G = G.subs({d_t: dt, d_r: dr})
    return (mu02 / dr) * (gamma - 1) - mean_loss_rate(dt) * (1 - G.subs(p, gamma - 1))


def loss_only_root(dims: str):
    """Root of :func:`gain_balance` with G -> 0 (must be the loss-only gamma_w)."""
    F = gain_balance(dims)
    G = [h for h in F.atoms(sp.hyper, sp.Pow) if h.has(gamma) and h.has(lam)]
    sol = sp.solve(F.subs({g: 0 for g in G}), gamma)
    if len(sol) != 1:
        raise RuntimeError(f"loss-only balance has roots {sol}")
    return sol[0]


@disk_cached
def quasi_smooth_limit(dims: str = "general") -> dict:
    """The gain-corrected gamma_w for beta -> -1 at theta -> inf (MA HCS rates).

    R = K d_r/mu02 at theta -> inf (limit of the MA gamma_w - 1, a function of beta and kappa)
    is rewritten in eps = 1 - lambda, which removes kappa: R = d_r/((d_t-1) eps (1-eps)). With
    G to O(z^2), z = 1 - lambda^2 = eps (2 - eps), the balance p - R (1 - G) is O(eps); its
    eps^1 coefficient vanishes at p = 2 + E[u]/E[u^2]. Returns ``{"R_inf", "gamma"}``.
    """
    eps = sp.Symbol("epsilon", positive=True)
    Eu, Eu2 = spin_fraction_moments(dims)
    if dims == "general":
        R = 1 / (Eu * eps * (1 - eps))   # the HD and HS form below, in E[u]
    else:
        R_b = sp.limit(gammas_ma(dims)["gamma_w"] - 1, theta, sp.oo)
        R = sp.factor(sp.cancel(R_b.subs(beta, 2 * (1 + kappa) * eps - 1)))
        if R.has(kappa):
            raise RuntimeError(f"R_inf depends on kappa at fixed eps: {R}")
    z = eps * (2 - eps)
    G = 1 - p / 2 * Eu * z + (p / 2) * (p / 2 - 1) / 2 * Eu2 * z ** 2
    F = sp.series(p - R * (1 - G), eps, 0, 2).removeO()
    if sp.simplify(F.coeff(eps, 0)) != 0:
        raise RuntimeError("the balance does not vanish at beta = -1")
    roots = [r for r in sp.solve(sp.factor(F.coeff(eps, 1)), p) if r != 0]
    return {"R_inf": R, "gamma": sp.factor(1 + roots[0])}

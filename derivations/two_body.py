"""Collisional integrals as two-body averages (thesis Table EPR_2body).

Regenerates tables/epr_2body.{csv,tex}, then writes the account docs/derivations/two_body.md.
Usage: python derivations/two_body.py [--account-only] [--tables-dir DIR] [--quiet]
"""
import sympy as sp

from kinetics_sym.derive import two_body as tb
from kinetics_sym.derive.balance import collisional_production
from kinetics_sym.derive.production import production_rates_ma
from kinetics_sym.pipeline.account import Account, account_main
from kinetics_sym.symbols import K_dt, X, alpha, beta, d_t, kappa, theta
from kinetics_sym.tables import structured_epr_row

SPECIAL = {"HD": (2, 1), "HS": (3, 3)}
#: the reduced coefficients of restitution in terms of alpha, beta, kappa
REDUCED = {tb.ABAR: (1 + alpha) / 2, tb.BBAR: kappa * (1 + beta) / (2 * (1 + kappa))}
#: rows psi whose Maxwellian average is a production rate: (row, rate, d of the rate)
SCALAR_ROWS = (("c1^2", "xi_t", 0), ("(c1^2+c2^2)/2", "xi_t", 0), ("w1^2", "xi_r", 1),
               ("(w1^2+w2^2)/2", "xi_r", 1))
G = tb.g_mag


def hemisphere_direct(k: int, dt: int):
    """int_+ dsigma (sigma.g^)^k by a direct polar-coordinate integral (g^ on the last axis)."""
    phi = sp.Symbol("phi", real=True)
    if dt == 2:
        return sp.integrate(sp.cos(phi) ** k, (phi, -sp.pi / 2, sp.pi / 2))
    return 2 * sp.pi * sp.integrate(sp.cos(phi) ** k * sp.sin(phi), (phi, 0, sp.pi / 2))


def maxwell_pair_average(row, dims: str):
    """<<row>> over a pair of reduced two-temperature Maxwellians, by conditioning on c12.

    c1, c2 ~ exp(-c^2) and w1, w2 ~ exp(-w^2): c1 = G + c12/2 with G independent of c12, and
    the spins independent of both, with <w_a w_b> = delta_ab/2. Given c12, every monomial of
    the table averages to a power of c12; then <<c12^k>> = 2^(k/2) Gamma((d_t+k)/2)/Gamma(d_t/2)
    (c12 is Gaussian with unit variance per component).
    """
    dt, dr = SPECIAL[dims]
    dot = tb.dot_symbol
    given_g = {sp.Integer(1): 1, dot("g", "c1"): G ** 2 / 2,
               dot("W", "W"): sp.Rational(dr, 4), dot("W", "w1"): sp.Rational(dr, 4),
               dot("g", "W") ** 2: G ** 2 / 4, dot("g", "W") * dot("g", "w1"): G ** 2 / 4}
    trip = tb.triple_symbol("c1", "g", "W")           # odd in the spins: averages to zero
    given_g.update({trip: 0, -trip: 0})
    out = sp.Integer(0)
    for mono, coeff in tb.two_body_monomials(tb.to_physical(row, dims)).items():
        c, p = mono.as_coeff_exponent(G)               # mono = (c12 power) * (the rest)
        value = sp.expand(G ** p * given_g[mono / G ** p])
        c, k = value.as_coeff_exponent(G)
        out += coeff * c * 2 ** (k / 2) * sp.gamma((dt + k) / 2) / sp.gamma(sp.Rational(dt, 2))
    return out


def build() -> Account:
    acc = Account("two_body", "Collisional integrals as two-body averages",
                  "For an arbitrary one-particle distribution phi, the collisional integral "
                  "I[psi] = <<int_+ dsigma (c12.sigma) (B - 1) psi>> of a test function psi is "
                  "integrated over the collision direction sigma in closed form, leaving "
                  "two-body averages <<...>> over (c1, c2, w1, w2) (thesis Table EPR_2body). "
                  "The entries are kept general in (d_t, d_r); the spin geometry enters "
                  "through m = d_r - d_t + 1 (m = 0 for disks, whose spin is normal to the "
                  "plane; m = 1 for spheres). They are divided by I_0 = beta_3. The printed "
                  "table differs from the derived one in four rows and in the I_0 of its "
                  "caption (docs/discrepancies.md, items 1-4); the Monte Carlo check of "
                  "tests/test_two_body.py and the Maxwellian route below decide for the "
                  "derivation.")
    acc.section("What is integrated")
    acc.integrate("(sigma.c12) Delta psi over the hemisphere sigma.c12 > 0, for psi = c1, w1, "
                  "c1^2, w1^2 and the pair sums (c1^2+c2^2)/2, (w1^2+w2^2)/2, with "
                  "q = abar (sigma.g) sigma + bbar [g - (sigma.g) sigma - 2 s sigma x W], "
                  "Delta c1 = -q, Delta w1 = -(kappa theta)^(-1/2) sigma x q, g = c12, "
                  "W = (w1 + w2)/2, s = (theta/kappa)^(1/2) (kinetics_sym/derive/two_body.py).",
                  sp.Eq(sp.Symbol("I_0"), tb.I_0))
    acc.identity("hemisphere moments", "int_+ (sigma.g^)^k = beta_k = pi^((d_t-1)/2) "
                 "Gamma((k+1)/2)/Gamma((k+d_t)/2), int_+ (sigma.g^)^k sigma = beta_(k+1) g^, "
                 "int_+ (sigma.g^)^k sigma sigma = A_k g^ g^ + B_k 1 with "
                 "B_k = (beta_k - beta_(k+2))/(d_t - 1), A_k = beta_(k+2) - B_k "
                 "(`kinetics_sym.derive.two_body.sigma_integral`).")
    acc.identity("spin geometry", "sigma x (sigma x W) = -P_c W with P_c W = W - m (sigma.W) "
                 "sigma, and triple products a.(sigma x b) = sigma.(b x a), so every "
                 "sigma-dependence is a product of factors sigma.v.")
    acc.identity("reduced coefficients", "abar = (1 + alpha)/2 and bbar = kappa (1 + beta)/"
                 "(2 (1 + kappa)) (used for the routes below; the table keeps abar, bbar).")

    acc.section("Independent routes")
    acc.route("the hemisphere moments beta_k (k = 0..4) of the engine equal direct "
              "polar-coordinate integrals for disks and spheres",
              [tb.beta_k(k).subs(d_t, dt) for dt in (2, 3) for k in range(5)],
              [hemisphere_direct(k, dt) for dt in (2, 3) for k in range(5)])
    table = tb.epr_two_body_table()
    for dims, (dt, dr) in SPECIAL.items():
        rates = production_rates_ma(dims)
        norm = tb.I_0.subs(d_t, dt) / K_dt.subs(d_t, dt)
        first = [-2 * norm * maxwell_pair_average(table[row], dims).subs(REDUCED)
                 / (dr if rot else dt) for row, _, rot in SCALAR_ROWS]
        acc.route(f"{dims}: the Maxwellian averages of the rows c1^2, (c1^2+c2^2)/2, w1^2 and "
                  "(w1^2+w2^2)/2 give the production rates xi_t* = -2 I[c^2]/(d_t K) and "
                  "xi_r* = -2 I[w^2]/(d_r K) of the one-particle moment engine (X = 0)",
                  first, [rates[key].subs(X, 0) for _, key, _ in SCALAR_ROWS],
                  "The two routes share only the collision rules: one integrates sigma first "
                  "for any phi, the other the Gaussian velocities first.")
    prod = collisional_production("general")
    acc.route("momentum is conserved for any phi: every term of I[c1] is odd under the exchange "
              "1 <-> 2 (c12 -> -c12, W12 -> W12), so its symmetric average vanishes",
              prod["momentum"], 0)
    acc.route("elastic smooth particles (abar = 1, bbar = 0) conserve the translational energy "
              "of every pair: the (c1^2+c2^2)/2 entry vanishes identically",
              table["(c1^2+c2^2)/2"].subs({tb.ABAR: 1, tb.BBAR: 0}), 0)
    acc.route("smooth particles (bbar = 0, beta = -1) exchange no spin: the w1, w1^2 and "
              "(w1^2+w2^2)/2 entries vanish",
              [table[k].subs(tb.BBAR, 0) for k in ("w1", "w1^2", "(w1^2+w2^2)/2")], [0, 0, 0])
    pidduck = {tb.ABAR: 1, tb.BBAR: kappa / (1 + kappa)}
    acc.route("Pidduck particles (alpha = beta = 1, so abar = 1 and bbar = kappa/(1+kappa)) "
              "conserve the total energy T_t (c1^2 + c2^2) + T_r (w1^2 + w2^2) of every pair, "
              "for every (d_t, d_r): (c1^2+c2^2)/2 + theta (w1^2+w2^2)/2 vanishes",
              (table["(c1^2+c2^2)/2"] + theta * table["(w1^2+w2^2)/2"]).subs(pidduck), 0)
    acc.section("Results (general d_t, d_r; <<...>> is the two-body average)")
    for row, value in table.items():
        acc.result(f"I[{row}]/I_0", structured_epr_row(value))
    acc.text("For disks (d_t = 2, d_r = 1) the spin is normal to the plane: m = 0 and every "
             "scalar product of an in-plane vector with W12 or w1 vanishes "
             "(`kinetics_sym.derive.two_body.to_physical`); spheres are d_t = d_r = 3.")
    return acc


if __name__ == "__main__":
    account_main("two_body", build)

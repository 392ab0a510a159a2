"""NSF transport coefficients by Chapman-Enskog (MA f^(0), first Sonine f^(1)).

Derives the flux-moment relaxation rates (kinetics_sym.derive.flux_rates, pair-invariant
collision integrals of kinetics_sym.derive.pair_moments) and the reduced coefficients eta*,
eta_b*, lambda*, mu*, xi (kinetics_sym.derive.chapman_enskog, and the Sonine-corrected
kinetics_sym.derive.chapman_enskog_sonine); regenerates kinetics_sym/generated/transport_ma.py,
transport_sonine.py and tables/transport_{ma,sonine}.{csv,tex}, tables/stability_maps.csv, then
writes the account docs/derivations/transport.md.
Usage: python derivations/transport.py [--account-only] [--tables-dir D] [--quiet]
"""
import sympy as sp

from kinetics_sym.derive import balance
from kinetics_sym.derive import chapman_enskog as ce
from kinetics_sym.derive import chapman_enskog_sonine as ces
from kinetics_sym.derive.production import h_theta, production_rates_ma, theta_hcs_ma
from kinetics_sym.derive.quasi_smooth import EPS, quasi_smooth_limits
from kinetics_sym.derive.sonine import maxwell_average
from kinetics_sym.derive.transport_forms import transport_form
from kinetics_sym.pipeline.account import Account, account_main
from kinetics_sym.symbols import (T_mean, alpha, beta, c_sq, d_r, d_t, kappa, n_dens, theta,
                                  w_sq, xi_ce)

SPECIAL = {"HD": 2, "HS": 3}
#: coefficients printed through their named rates (mu* is left out: module notes of the page)
PRINTED = ("eta", "eta_b", "lambda", "xi")


def _bdks(d):
    """Inelastic smooth first-Sonine oracle of tests/test_transport_ce.py (Brey-Dufty-Kim-Santos
    1998, Garzo-Dufty; a2 = 0), in d dimensions: nu_eta*, nu_kappa*, zeta*."""
    nu_eta = sp.Rational(3, 4 * d) * (1 - alpha + sp.Rational(2 * d, 3)) * (1 + alpha)
    nu_kappa = (1 + alpha) / d * (sp.Rational(d - 1, 2)
                                  + sp.Rational(3 * (d + 8), 16) * (1 - alpha))
    zeta = sp.Rational(d + 2, 4 * d) * (1 - alpha ** 2)
    return nu_eta, nu_kappa, zeta


def _quasi_smooth_forms(dims):
    """The quasi-smooth closed forms of docs/transport.md, the oracle of
    tests/test_transport_limits.py: {name: (power of 1 + beta, coefficient)}."""
    a = alpha
    if dims == "HD":
        return {"eta": (0, 2 / ((2 - a) * (1 + a))), "eta_b": (0, 2 / (1 - a ** 2)),
                "lambda": (0, sp.Rational(3, 4) / (1 + a)),
                "mu": (-1, (1 - a) * (1 + kappa) / (kappa * (1 + a))),
                "xi": (1, 1 / ((1 - a ** 2) * (1 + kappa)))}
    return {"eta": (0, 24 / ((1 + a) * (19 - 7 * a))),
            "eta_b": (0, sp.Rational(8, 5) / (1 - a ** 2)),
            "lambda": (0, sp.Rational(48, 25) / (1 + a)),
            "mu": (-1, sp.Rational(48, 25) * (1 - a) * (1 + kappa) / (kappa * (1 + a))),
            "xi": (1, sp.Rational(2, 3) / ((1 - a ** 2) * (1 + kappa)))}


def _balance(acc: Account) -> None:
    acc.section("Balance equations",
                "The moment equations d_t M[psi] + d_i M[v_i psi] = J[psi] of the Boltzmann "
                "equation for psi = 1, m v, m v^2/2, I omega^2/2, taken in explicit Cartesian "
                "coordinates (every field a function of t, x_1..x_D) and recognised in the "
                "vocabulary div u, div P, P:grad u, div q_t, div q_r (coefficients solved for, "
                "never typed in; kinetics_sym/derive/balance.py). The temperatures follow by "
                "the product rule from T_t = 2 e_t/(d_t n), T_r = 2 e_r/(d_r n).")
    W = balance.VOCABULARY
    dens = balance.density_balance(3)
    acc.route("the recognised vector forms of the density, momentum and energy equations are "
              "the same in D = 2 and D = 3 coordinates", balance.density_balance(2), dens)
    T_t, T_r, xi_t, xi_r = sp.symbols("T_t T_r xi_t xi_r", real=True)
    eqs = balance.temperature_balance("general")
    T = (d_t * T_t + d_r * T_r) / (d_t + d_r)
    zeta = (d_t * xi_t * T_t + d_r * xi_r * T_r) / ((d_t + d_r) * T)
    n = n_dens
    acc.route("D_t T_t, D_t T_r, D_t T and zeta equal the thesis appendix forms (Eqs. TtBE, "
              "TrBE, TBE, Haffs_law_IRHS; the oracle of tests/test_balance.py), symbolic in "
              "(d_t, d_r)",
              [eqs["T_t"], eqs["T_r"], eqs["T"], eqs["zeta"]],
              [-2 / (d_t * n) * (W["div_q_t"] + W["P_grad_u"]) - xi_t * T_t,
               -2 / (d_r * n) * W["div_q_r"] - xi_r * T_r,
               -2 / ((d_t + d_r) * n) * (W["div_q_t"] + W["div_q_r"] + W["P_grad_u"]) - zeta * T,
               zeta])
    rates = production_rates_ma("general")
    acc.route("the cooling rate of the balance equation, with T_r = theta T_t and the MA "
              "production rates, is the zeta* of the production stage",
              eqs["zeta"].subs({T_r: theta * T_t, xi_t: rates["xi_t"], xi_r: rates["xi_r"]}),
              rates["zeta"])
    prod = balance.collisional_production("general")
    acc.route("mass and momentum are collisional invariants for any f (J[1] = 0; every term of "
              "I[c1] is odd under the exchange of the particles)",
              [prod["mass"], prod["momentum"]], [0, 0])


def _chapman_enskog(acc: Account) -> None:
    acc.section("Chapman-Enskog, first order: what is integrated",
                "f^(0) is the local HCS in the Maxwellian approximation (a two-temperature "
                "Maxwellian with T_t = tau_t T, T_r = tau_r T, tau_t = (d_t + d_r)/(d_t + d_r "
                "theta)); f^(1) = A.grad T + B.grad n + C_ij d_j u_i + E div u solves "
                "d_t^(0) f^(1) + L f^(1) = -(D_t^(1) + V.grad) f^(0) with the first-order "
                "balance equations above (P^(0) = n T_t I, q^(0) = 0, zeta^(1) = -xi div u).")
    acc.integrate("the sources (derivatives of ln f^(0)) and the collision integrals of the "
                  "first-Sonine trial functions c (c^2 - (d_t+2)/2), c (w^2 - d_r/2) (heat "
                  "fluxes), c_i c_j - c^2 delta_ij/d_t (stress) and the temperature split "
                  "(c^2 - d_t/2, w^2 - d_r/2), projected on q_t, q_r, P_xy, T_t "
                  "(kinetics_sym/derive/flux_rates.py, chapman_enskog.py). Each projected "
                  "equation is a small linear system in the rates nu_eta*, nu_ab*, R_ab, zeta* "
                  "(units of nu = K n sigma^(d_t-1) (2 T_t/m)^(1/2)), solved by "
                  "linear_eq_to_matrix and LU.")
    acc.identity("reduction", "eta* = eta/eta_0(T_t), eta_b* = eta_b/eta_0(T_t), lambda* = "
                 "lambda/lambda_0(T_t), mu* = n mu/(T_t lambda_0(T_t)), with eta_0, lambda_0 "
                 "the same formulas at alpha = 1, beta = -1, theta = 1 (elastic smooth).")
    acc.identity("zeta^(0) structure", "each unknown scales as (its source)/nu with nu ~ n "
                 "T^(1/2), so T d/dT gives an exponent p and d_t grad T = -grad(zeta^(0) T): "
                 "the combinations nu - p zeta* of kinetics_sym.derive.chapman_enskog."
                 "ce_structure.")

    acc.section("Chapman-Enskog: independent routes")
    src = ce.ce_sources("general")
    tau_t, tau_r = ce.temperature_fractions("general")
    energy = tau_t * T_mean * c_sq + tau_r * T_mean * w_sq
    acc.route("solvability (general d_t, d_r): the sources carry no mass or momentum, B "
              "vanishes for the Maxwellian f^(0), and the energy moment of the E source is the "
              "first-order cooling -(d_t + d_r) n T xi/2 for any xi",
              [src["B"], maxwell_average(c_sq * src["A"], "general"),
               maxwell_average(src["E"], "general"),
               n_dens * maxwell_average(energy * src["E"], "general")],
              [0, 0, 0, -(d_t + d_r) * n_dens * T_mean * xi_ce / 2])
    st = ce.ce_structure("general")
    acc.route("the zeta^(0) terms have the inelastic smooth structure nu_eta - zeta/2, "
              "nu_kappa - 2 zeta, nu_kappa - 3 zeta/2 of Brey-Dufty-Kim-Santos (1998; the "
              "oracle of tests/test_transport_ce.py)",
              [st["C"], st["A"] + st["gradT_T"], st["B"], st["gradT_n"]],
              [sp.Rational(1, 2), 2, sp.Rational(3, 2), 1])
    tr = {dims: ce.transport_ma(dims) for dims in SPECIAL}
    for dims, d in SPECIAL.items():
        cums = {s: 0 for s in ces.sonine_arguments(dims)}
        ma_mom, sn_mom = ce.source_moments(dims), ces.source_moments_sonine(dims)
        acc.route(f"{dims}: at zero cumulants the Sonine source moments (integration by parts, "
                  "derivatives of exact moments of f^(0)) equal the MA ones (derivatives of "
                  "ln f^(0))",
                  [*ma_mom["A"], *ma_mom["B"], ma_mom["C"][0], ma_mom["E"]],
                  [x.subs(cums) for x in (*sn_mom["A"], *sn_mom["B"], sn_mom["C"][0],
                                          sn_mom["E"])])
        acc.route(f"{dims}: at zero cumulants the Sonine-corrected eta* is the MA eta*",
                  ces.transport_sonine(dims)["eta"].subs(cums), tr[dims]["eta"])
        nu_eta, nu_kappa, zeta = _bdks(d)
        kappa_ihs = sp.Rational(d - 1, d) / (nu_kappa - 2 * zeta)
        smooth = {beta: -1, theta: 0}
        t0 = ce.temperature_fractions(dims)[0].subs(theta, 0)
        acc.route(f"{dims}: smooth particles (beta = -1, theta = 0) give the inelastic smooth "
                  "first-Sonine coefficients of Brey-Dufty-Kim-Santos / Garzo-Dufty (the "
                  "oracle of tests/test_transport_ce.py; lambda_t* = tau_t kappa*), and no "
                  "rotational, bulk or cooling-rate coefficient",
                  [tr[dims][k].subs(smooth) for k in ("zeta", "eta", "lambda_t", "mu_t",
                                                      "lambda_r", "mu_r", "eta_b", "xi")],
                  [zeta * 4 / (d + 2), 1 / (nu_eta - zeta / 2), t0 * kappa_ihs,
                   zeta * kappa_ihs / (nu_kappa - 3 * zeta / 2), 0, 0, 0, 0])
    pid = {alpha: 1, beta: 1, theta: 1}
    K = kappa
    acc.route("Pidduck spheres (alpha = beta = 1, theta_HCS = 1) are Chapman and Cowling's "
              "perfectly rough spheres in their first approximation (the oracle of "
              "tests/test_transport_ce.py): eta*, eta_b*, lambda*",
              [theta_hcs_ma("HS").subs({alpha: 1, beta: 1})]
              + [tr["HS"][k].subs(pid) for k in ("eta", "eta_b", "lambda")],
              [1, 6 * (1 + K) ** 2 / (6 + 13 * K), (1 + K) ** 2 / (10 * K),
               12 * (1 + K) ** 2 * (37 + 151 * K + 50 * K ** 2)
               / (25 * (12 + 75 * K + 101 * K ** 2 + 102 * K ** 3))])
    acc.route("Pidduck disks and spheres conserve energy: mu* = xi = zeta* = 0",
              [tr[dims][k].subs(pid) for dims in SPECIAL for k in ("mu", "xi", "zeta")],
              [0] * 6)
    for dims in SPECIAL:
        limits = quasi_smooth_limits(dims)
        h0 = sp.cancel(h_theta(dims).subs(beta, -1 + EPS) * EPS ** 2).subs(EPS, 0)
        forms = _quasi_smooth_forms(dims)
        acc.route(f"{dims}: quasi-smooth limit beta -> -1 at theta_HCS ~ 2 h_0 (1 + beta)^-2 "
                  "(exact Laurent series of kinetics_sym/derive/quasi_smooth.py): eta*, eta_b*, "
                  "lambda* finite, mu* ~ (1 + beta)^-1, xi ~ (1 + beta), the closed forms of "
                  "docs/transport.md (the oracle of tests/test_transport_limits.py)",
                  [limits["theta_hcs"][0], limits["theta_hcs"][1]]
                  + [x for k in forms for x in limits[k]],
                  [-2, 2 * h0] + [x for k in forms for x in forms[k]])
    forms = {name: transport_form(name, "HD", "ma") for name in PRINTED}
    exact = ("eta", "eta_b", "xi")
    acc.route("HD: the printed forms of eta*, eta_b* and xi through the named rates (the same "
              "solver with the rates as placeholders), with the derived rates substituted, "
              "equal the derived coefficients",
              [forms[name][0].xreplace(forms[name][1]) for name in exact],
              [tr["HD"][name] for name in exact],
              "(For lambda* the exact comparison takes minutes of CPU; "
              "tests/test_transport_sonine_latex.py compares the forms at a rational point.)")

    acc.section("Results (HD, MA f^(0), first Sonine; evaluate at theta = theta_HCS)",
                "Each coefficient through its named collision rates (nu_eta*, the heat-flux "
                "rates nu_ab*, the temperature response R_ab, zeta*), each rate printed beside "
                "it, as `kinetics-sym latex <name> --dims HD --approx ma` prints it. mu* is "
                "left out of this page: its named-rate form takes minutes of CPU to factor "
                "(`kinetics-sym latex mu --dims HD` prints it); its quasi-smooth limit is "
                "checked above. The Sonine-corrected forms (`--approx sonine`) and the "
                "spheres are in the generated modules and `kinetics-sym latex`.")
    labels = {"eta": "eta*", "eta_b": "eta_b*", "lambda": "lambda* = lambda_t* + lambda_r*",
              "xi": "xi (zeta^(1) = -xi div u)"}
    for name in PRINTED:
        main, names = forms[name]
        acc.result(labels[name], main, names=names)


def build() -> Account:
    acc = Account("transport", "Navier-Stokes-Fourier transport coefficients by Chapman-Enskog",
                  "The shear and bulk viscosities eta*, eta_b*, the thermal conductivity "
                  "lambda* = lambda_t* + lambda_r*, the Dufour-like coefficient mu* and the "
                  "cooling-rate coefficient xi of a dilute gas of inelastic rough hard disks "
                  "and spheres, by the Chapman-Enskog method around the HCS (thesis chapter "
                  "'Nonhomogeneous states in the IRHS model'): f^(0) in the Maxwellian "
                  "approximation (and, as a second approximation, the Sonine HCS), f^(1) in "
                  "the first Sonine approximation. The balance equations it needs are derived "
                  "from the Boltzmann equation first. Disks and spheres only: the general "
                  "(d_t, d_r) coefficients (minutes of CPU when cold) are checked against them "
                  "in the slow test suite.")
    _balance(acc)
    _chapman_enskog(acc)
    return acc


if __name__ == "__main__":
    account_main("transport", build)

"""Driven steady states: splitting thermostat (Article 6) and Langevin drag (Articles 1, 4).

Regenerates kinetics_sym/generated/driven_ma.py and driven_sonine.py, then writes the account
docs/derivations/driven.md.
Usage: python derivations/driven.py [--account-only] [--generated-dir DIR] [--quiet]
"""
import sympy as sp

from kinetics_sym.derive import drag, drag_rough, splitting, splitting_tails
from kinetics_sym.derive import splitting_sonine as ssn
from kinetics_sym.derive.production import production_rates_ma
from kinetics_sym.derive.smooth import smooth_hcs
from kinetics_sym.pipeline.account import Account, account_main
from kinetics_sym.symbols import K_dt, T_b, X, alpha, beta, d_r, d_t, eps, kappa, tau, theta, xi0

SPECIAL = {"HD": (2, 1), "HS": (3, 3)}
#: P = x_t^(3/2) = (T_t/T_wn)^(3/2), the steady-state unknown of the splitting thermostat
P = sp.Symbol("P", positive=True)


def _ma_rates(dims):
    rates = production_rates_ma(dims)
    return rates["xi_t"].subs(X, 0), rates["xi_r"].subs(X, 0)


def _splitting(acc: Account) -> None:
    acc.section("Splitting thermostat: what is integrated",
                "The homogeneous BFPE of thesis Eq. BFPE_epsilon_ST: a white noise of total "
                "intensity nu_wn T_wn split between the velocities (a fraction 1 - eps) and the "
                "angular velocities (eps). Reduced units T_wn = m = 1, t* = nu_wn t, "
                "x_t = T_t/T_wn, theta = T_r/T_t, tau = T/T_wn; the collision frequency is "
                "nu = nu_wn x_t^(1/2).")
    acc.integrate("the noise adjoint (chi^2/2) nabla^2 psi averaged over f for psi = v^2 and "
                  "omega^2 (kinetics_sym/derive/fokker_planck.py), and the collisional moments "
                  "of psi = c^2, w^2 (Maxwellian closure) or of the fourth-degree moments "
                  "(Sonine closure, f = phi_M (1 + a20 Psi20 + a02 Psi02 + a11 Psi11 "
                  "[+ a00_1 Psi00^(1)])).")
    acc.identity("exact energy balance", "dx_t/dt* = -xi_t* x_t^(3/2) + (1 - eps)/2 and "
                 "dx_r/dt* = -xi_r* x_t^(1/2) x_r + eps d_t/(2 d_r) for any f (Article 6 Eqs. "
                 "23); the MA closes them with the production rates of "
                 "kinetics_sym/derive/production.py at zero mean spin.")
    acc.identity("steady state", "with P = x_t^(3/2): xi_t* P = (1 - eps)/2 and theta xi_r* P = "
                 "eps d_t/(2 d_r); their ratio eps d_t xi_t* = (1 - eps) d_r theta xi_r* is "
                 "linear in theta (both sides affine), solved by linear_eq_to_matrix and LU.")
    acc.identity("Sonine steady equations", "at the steady state the heating and cooling "
                 "rescalings cancel, and mu[psi] = (mu20/(2 d_t)) <nabla_c^2 psi> + "
                 "(mu02/(2 d_r)) <nabla_w^2 psi> for the fourth-degree psi, affine in the "
                 "cumulants at fixed theta (kinetics_sym/derive/splitting_sonine.py).")

    acc.section("Splitting thermostat: independent routes")
    inj = splitting.splitting_injection("general")
    acc.route("the noise injects d T/dt* = d_t/(2 (d_t + d_r)) into the mean temperature for "
              "every split eps", (d_t * inj["T_t"] + d_r * inj["T_r"]) / (d_t + d_r),
              d_t / (2 * (d_t + d_r)))
    steady = {dims: splitting.splitting_steady_ma(dims) for dims in SPECIAL}
    for dims, st in steady.items():
        part = splitting.splitting_partial_evolution(dims, "ma")
        at_st = {P: st["P_st"], theta: st["theta_st"]}
        acc.route(f"{dims}: the closed-form (theta_st, P_st) is a fixed point of the MA "
                  "equations dx_t/dt* = dx_r/dt* = 0",
                  [v.subs(splitting.x_t, P ** sp.Rational(2, 3)).subs(at_st)
                   for v in part.values()], [0, 0])
    acc.route("eps = 0 (translational noise only): theta_st = kappa (1 + beta)/(1 + 2 kappa - "
              "beta), independent of alpha (disks and spheres; the classic translationally "
              "driven value)", [st["theta_st"].subs(eps, 0) for st in steady.values()],
              [kappa * (1 + beta) / (1 + 2 * kappa - beta)] * 2)
    acc.route("Pidduck (alpha = beta = 1): equipartition theta_st = 1 for every eps",
              [st["theta_st"].subs({alpha: 1, beta: 1}) for st in steady.values()], [1, 1])
    acc.route("eps = 1 (rotational noise only): theta_st is the root of xi_t*(theta) = 0",
              [_ma_rates(dims)[0].subs(theta, st["theta_st"].subs(eps, 1))
               for dims, st in steady.items()], [0, 0])
    for dims, (dt, dr) in SPECIAL.items():
        sysm = ssn.steady_system(dims)
        k = K_dt.subs(d_t, dt)
        acc.route(f"{dims}: the Maxwellian part of the Sonine mu20, mu02 gives the MA "
                  "production rates xi_t* = 2 mu20/(d_t K), xi_r* = 2 mu02/(d_r K)",
                  [2 * sysm["mu20"]["0"] / (dt * k), 2 * sysm["mu02"]["0"] / (dr * k)],
                  list(_ma_rates(dims)))
        rows = sysm["rows"]
        acc.route(f"{dims}: the steady Sonine rows do not contain eps (the split enters only "
                  "through the theta balance), and at alpha = beta = theta = 1 the Maxwellian "
                  "solves them (collisional equilibrium)",
                  [sp.diff(e, eps) for r in rows.values() for e in r.values()]
                  + [r["0"].subs({alpha: 1, beta: 1, theta: 1}) for r in rows.values()],
                  [0] * (sum(len(r) for r in rows.values()) + len(rows)))
        row = {c: v.subs(beta, -1) for c, v in rows["mu_4_0_0"].items()}
        a2_wn = -row["0"] / row["a20"]
        acc.route(f"{dims}: smooth particles (beta = -1): the c^4 row decouples from a02, a11 "
                  "and its root is van Noije and Ernst's white-noise a2 (the test oracle of "
                  "tests/test_driven_sonine.py)",
                  [row[c] for c in row if c not in ("0", "a20")] + [a2_wn],
                  [0] * (len(row) - 2)
                  + [16 * (1 - alpha) * (1 - 2 * alpha ** 2)
                     / (73 + 56 * dt - 24 * alpha * dt - 105 * alpha
                        + 30 * (1 - alpha) * alpha ** 2)])

    acc.section("Splitting thermostat: results")
    for dims in SPECIAL:
        acc.result(f"theta_st ({dims}, MA)", steady[dims]["theta_st"])
    acc.result("P_st = (T_t/T_wn)^(3/2) (HD, MA)", steady["HD"]["P_st"],
               note="theta_st substituted; tau_st = P_st^(2/3) (d_t + d_r theta_st)/(d_t + d_r)")
    row = {c: v.subs(beta, -1) for c, v in ssn.steady_system("HD")["rows"]["mu_4_0_0"].items()}
    acc.result("a2 of the white-noise steady state (HD, from the Sonine c^4 row at beta = -1)",
               sp.factor(sp.cancel(-row["0"] / row["a20"])))
    tails = splitting_tails.tail_rates("general")
    acc.result("gamma_c^st (general d_t; P_c ~ exp(-gamma_c^st c^(3/2)))", tails["gamma_c_st"],
               note="in mu20 = d_t K xi_t*/2 of the steady state")
    acc.result("gamma_w^st (general d_t; P_w ~ exp(-gamma_w^st w))", tails["gamma_w_st"])


def _drag(acc: Account) -> None:
    acc.section("Langevin drag: what is integrated",
                "The BFPE of thesis Eq. BFPE_NLD, df/dt - d/dv . [xi(v) (v + (T_b/m) d/dv) f] "
                "= J[f, f] with xi(v) = xi0 (1 + gamma m v^2/T_b), for smooth particles "
                "(Articles 1 and 4); rough particles with or without a rotational bath "
                "(MA). Units m = T_b = 1, t* = nu_b t, xi0 in units of nu_b, x = (T/T_b)^(1/2).")
    acc.integrate("the drag adjoint of v^2k averaged over f with M_k = (2 tau)^k (d/2)_k "
                  "[1 + sum r_kj a_j] (thesis Eq. comp_moments_ck_Max), and the smooth "
                  "collisional moments mu_2k of kinetics_sym/derive/smooth.py; schemes ma "
                  "(a_j = 0), sonine (tau, a2), sonine_a3 (tau, a2, a3), linearised in the "
                  "cumulants (kinetics_sym/derive/drag.py).")
    acc.identity("steady state", "at fixed x the cumulant rows are affine in the cumulants "
                 "(Cramer's rule); the tau row at those cumulants fixes x. In the MA the tau "
                 "row is a quartic in x with one sign change (Descartes: one positive root).")

    acc.section("Langevin drag: independent routes")
    for dims, (dt, _) in SPECIAL.items():
        sysc = drag.drag_cumulant_system(dims, "sonine")
        quartic = sum(c * drag.x_sqrt ** (4 - i) for i, c in enumerate(drag.drag_ma_quartic(dims)))
        acc.route(f"{dims}: the MA quartic (scheme ma) is the a2-free part of the tau row of "
                  "the Sonine scheme", sysc["tau_0"], quartic)
        a2_st = drag.drag_steady_cumulants(dims, "sonine")["a2"]
        acc.route(f"{dims}: without the bath (xi0 = 0) the steady a2 is the HCS a2 of the "
                  "Sonine account (kinetics_sym/derive/smooth.py, general d_t at d_t = "
                  f"{dt})", a2_st.subs(xi0, 0),
                  smooth_hcs("general", "linear_a2")["a2"].subs(d_t, dt))
        acc.route(f"{dims}: an elastic gas (alpha = 1) is in equilibrium with the bath: at "
                  "x = 1 the steady a2 and the tau row vanish for every xi0 and gamma",
                  [a2_st.subs({alpha: 1, drag.x_sqrt: 1}),
                   drag.drag_steady_residual(dims, "sonine").subs({alpha: 1, drag.x_sqrt: 1})],
                  [0, 0])
    acc.route("the critical gamma above which a2_st > 0 as alpha -> 1 is Article 4's "
              "gamma_c = 1/(3 (d_t + 2)) (the oracle of tests/test_driven_drag.py)",
              [drag.drag_gamma_critical(dims) for dims in SPECIAL],
              [sp.Rational(1, 3 * (dt + 2)) for dt, _ in SPECIAL.values()])
    steady = {dims: splitting.splitting_steady_ma(dims) for dims in SPECIAL}
    for dims in SPECIAL:
        acc.route(f"{dims}, rough particles: the bath terms are those of the smooth drag "
                  "equations (at alpha = 1, where collisions do not dissipate), and without "
                  "the rotational bath theta_st is the translationally driven value of the "
                  "splitting thermostat at eps = 0",
                  [drag_rough.bath_rates(dims, "both")["tau_t"],
                   drag_rough.drag_rough_steady(dims, "translational")["theta"]],
                  [drag.drag_evolution(dims, "ma")["tau"].subs(
                      {T_b: 1, alpha: 1, tau: drag_rough.x_t ** 2}),
                   steady[dims]["theta_st"].subs(eps, 0)])

    acc.section("Langevin drag: results")
    acc.result("steady a2 (HD, scheme sonine)", drag.drag_steady_cumulants("HD", "sonine")["a2"],
               note="a function of x = (T_st/T_b)^(1/2), the root of the tau row")
    coeffs = drag.drag_ma_quartic("HD")
    acc.result("MA steady condition (HD): sum_i c_i x^i = 0",
               sum(c * drag.x_sqrt ** (4 - i) for i, c in enumerate(coeffs)))
    acc.result("theta_st of rough disks with the rotational bath (MA)",
               drag_rough.drag_rough_steady("HD", "both")["theta"],
               note="a function of x = (T_t/T_b)^(1/2)")


def build() -> Account:
    acc = Account("driven", "Driven homogeneous steady states",
                  "Two ways of keeping a granular gas in a homogeneous steady state: the "
                  "splitting thermostat of Article 6, a white noise shared between the "
                  "translational and rotational degrees of freedom (fraction eps on the spins), "
                  "in the Maxwellian approximation and in the first Sonine approximation, with "
                  "the high-velocity tails of its steady state; and Langevin drag with linear "
                  "and quadratic friction (Articles 1 and 4), for smooth particles in the "
                  "Sonine schemes and for rough particles in the MA.")
    _splitting(acc)
    _drag(acc)
    return acc


if __name__ == "__main__":
    account_main("driven", build)

"""The one owner of every SymPy symbol used by the derivations.

Importing this module imports SymPy; the numeric API never imports it.
"""
import sympy as sp

__all__ = [
    "d_t", "d_r", "alpha", "beta", "kappa", "theta", "X", "K_dt", "Omega_dt",
    "alpha_bar", "beta_bar", "PARAMETERS",
]

d_t = sp.Symbol("d_t", positive=True, integer=True)
d_r = sp.Symbol("d_r", positive=True, integer=True)
alpha = sp.Symbol("alpha", real=True)
beta = sp.Symbol("beta", real=True)
kappa = sp.Symbol("kappa", positive=True)
theta = sp.Symbol("theta", positive=True)
#: X-tilde = I Omega_bar^2 / (d_r T_r), the mean-spin fraction of the rotational energy.
X = sp.Symbol("X", nonnegative=True)

#: Reduced coefficients of restitution, thesis Eq. (red_coef_rest).
alpha_bar = (1 + alpha) / 2
beta_bar = kappa / (1 + kappa) * (1 + beta) / 2

#: K_{d_t} of the collision frequency nu = K n sigma^{d_t-1} v_th, thesis Eq. (nuwn).
K_dt = sp.sqrt(2) * sp.pi ** ((d_t - 1) / 2) / sp.gamma(d_t / 2)
#: Total solid angle of the unit sphere in d_t dimensions.
Omega_dt = 2 * sp.pi ** (d_t / 2) / sp.gamma(d_t / 2)

PARAMETERS = {"alpha": alpha, "beta": beta, "kappa": kappa, "theta": theta, "X": X}

#: Placeholders for one-particle polynomials psi(c^2, w^2, c.w) and Sonine weight factors.
c_sq = sp.Symbol("c_sq", nonnegative=True)
w_sq = sp.Symbol("w_sq", nonnegative=True)
c_dot_w = sp.Symbol("c_dot_w", real=True)
__all__ += ["c_sq", "w_sq", "c_dot_w"]

#: Sonine cumulants: smooth a_2, a_3 (thesis Eq. sonine_expansion_c) and the rough truncation
#: a20 = a_20^(0), a02 = a_02^(0), a11 = a_11^(0), a00_1 = a_00^(1) (Eq. Sonine_expansion_IRHS).
a2 = sp.Symbol("a2", real=True)
a3 = sp.Symbol("a3", real=True)
a20 = sp.Symbol("a20", real=True)
a02 = sp.Symbol("a02", real=True)
a11 = sp.Symbol("a11", real=True)
a00_1 = sp.Symbol("a00_1", real=True)
__all__ += ["a2", "a3", "a20", "a02", "a11", "a00_1"]

#: Chapman-Enskog bookkeeping (kinetics_sym.derive.chapman_enskog): number density, mean
#: temperature T = (d_t T_t + d_r T_r)/(d_t + d_r), V^2 and omega^2 at fixed velocity (m = 1,
#: I = kappa/4), and the cooling-rate transport coefficient xi of zeta^(1) = -xi div u.
n_dens = sp.Symbol("n", positive=True)
T_mean = sp.Symbol("T", positive=True)
V_sq = sp.Symbol("V_sq", nonnegative=True)
omega_sq = sp.Symbol("omega_sq", nonnegative=True)
xi_ce = sp.Symbol("xi", real=True)
__all__ += ["n_dens", "T_mean", "V_sq", "omega_sq", "xi_ce"]
#: Reduced wave number k* = k ell of the linear stability analysis (ell the mean free path,
#: thesis Eq. mean_free_path) and the growth rate (eigenvalue) in units of nu.
k_wave = sp.Symbol("k", positive=True)
growth = sp.Symbol("lam")
__all__ += ["k_wave", "growth"]

"""Entropy functionals of driven states: local-equilibrium Kullback-Leibler divergence.

Stage "thermostats and memory effects". The Kullback-Leibler divergence (KLD) of a Maxwellian at
temperature T from one at T_ref, per particle, is D_LE = (d/2) (r - 1 - ln r), r = T/T_ref
(Article 1 Eq. 12b: the local-equilibrium part of D(f|f_eq)). It is derived here from the
Gaussian integral of one component, int N(v; r) ln[N(v; r)/N(v; 1)] dv, times the number of
components d. Article 6's thermal distance (Eq. 32) is a function of T/T_st only with the same
properties (positive, convex, zero only at T = T_st); :func:`thermal_distance` takes D_LE over
the d_t + d_r degrees of freedom, i.e. both Maxwellians share theta (docs/driven.md).
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.derive.production import dims_values

__all__ = ["ratio", "kld_maxwellians", "thermal_distance"]

#: r = T/T_ref
ratio = sp.Symbol("r", positive=True)


def kld_maxwellians(d):
    """D(f_M(T) | f_M(T_ref)) per particle in d dimensions, as a function of r = T/T_ref.

    >>> kld_maxwellians(1)
    r/2 - log(r)/2 - 1/2
    """
    v = sp.Symbol("v", real=True)

    def gauss(var):
        return sp.exp(-v**2 / (2 * var)) / sp.sqrt(2 * sp.pi * var)
    log_ratio = sp.expand_log(sp.log(gauss(ratio) / gauss(1)), force=True)
    one = sp.integrate(sp.expand(gauss(ratio) * log_ratio), (v, -sp.oo, sp.oo))
    return sp.expand(d * sp.powsimp(one))


def thermal_distance(dims: str = "general"):
    """Thermal distance of Article 6 (Eq. 32): :func:`kld_maxwellians` with d = d_t + d_r."""
    dt, dr = dims_values(dims)
    return sp.expand(kld_maxwellians(dt + dr))

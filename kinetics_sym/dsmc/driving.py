"""Driving effects applied in the free-streaming stage of each DSMC step.

Simulation units: m = sigma = 1, n sigma^(d_t-1) = 1, T_ref = 1 (T_wn or T_b), and the step
``dt`` is reduced time dt* = nu_ref dt. Velocities in the state are multiplied by the scale factor
``scale`` (1 in driven runs), which the drivers take into account.

* Splitting thermostat (thesis Eqs. ``eom_ST_pos_vel_ang`` and ``ST_eqs_scheme``)::

      v <- v + sqrt(nu_wn T_wn (1-eps)/(2m) dt) Y_t,
      w <- w + sqrt(nu_wn T_wn eps d_t/(2 I d_r) dt) Y_r

  i.e. variances (1-eps)/2 dt* and eps d_t/(2 I d_r) dt* in units T_wn = 1, I = kappa/4.
* Langevin drag with xi(v) = xi0 (1 + gamma m v^2/T_b), Ito scheme with
  xi_eff = xi0 (1 - 2 gamma + gamma m v^2/T_b) (thesis Eq. ``eff_LE_Ito`` and the appendix scheme)::

      v <- v [1 - xi_eff(v) dt] + sqrt(chi^2(v) dt) Y,   chi^2(v) = 2 T_b xi(v)/m

  with xi0 given reduced, xi0* = xi0/nu_b.
"""
from __future__ import annotations

import numpy as np

from kinetics_sym.dsmc.scene import Driving

__all__ = ["apply_driving", "driving_in_sim_units"]


def driving_in_sim_units(driving: Driving, T_ref: float) -> Driving:
    """Express a driving in simulation units where the scene's reference temperature is 1."""
    return Driving(type=driving.type, T_wn=driving.T_wn / T_ref, eps=driving.eps,
                   xi0=driving.xi0, gamma=driving.gamma, T_b=driving.T_b / T_ref)


def apply_driving(driving: Driving, v: np.ndarray, w: np.ndarray | None, dt: float,
                  rng: np.random.Generator, d_t: int, d_r: int, kappa: float,
                  scale: float = 1.0) -> None:
    """Advance velocities in place over reduced time ``dt`` under ``driving`` (sim units).

    Draws no random numbers for ``type == 'none'``. ``T_wn``/``T_b`` are in simulation units
    (see :func:`driving_in_sim_units`); with T_ref = T_wn (or T_b) = 1 the noise frequency is
    nu_wn = nu_ref, so ``dt`` is dt* = nu_wn dt.
    """
    kind = driving.type
    if kind == "none" or dt <= 0.0:
        return
    if kind == "splitting":
        # nu_wn T_wn: with T_wn in sim units, nu_wn/nu_ref = sqrt(T_wn)
        amp = driving.T_wn ** 1.5 * dt
        if driving.eps < 1.0:
            st = scale * np.sqrt(0.5 * (1.0 - driving.eps) * amp)
            v += st * rng.standard_normal(v.shape)
        if driving.eps > 0.0 and w is not None:
            inertia = 0.25 * kappa
            sr = scale * np.sqrt(0.5 * driving.eps * d_t / (inertia * d_r) * amp)
            w += sr * rng.standard_normal(w.shape)
        return
    if kind == "langevin":
        # time unit 1/nu_ref; xi0 = xi0* nu_b and nu_b/nu_ref = sqrt(T_b)
        xi0 = driving.xi0 * np.sqrt(driving.T_b)
        tb, g = driving.T_b, driving.gamma
        if g == 0.0:
            v *= 1.0 - xi0 * dt
            v += (scale * np.sqrt(2.0 * tb * xi0 * dt)) * rng.standard_normal(v.shape)
            return
        v2 = np.einsum("ij,ij->j", v, v) / (scale * scale)
        xi_eff = xi0 * (1.0 - 2.0 * g + g * v2 / tb)
        chi = np.sqrt(2.0 * tb * xi0 * (1.0 + g * v2 / tb) * dt)
        noise = rng.standard_normal(v.shape)
        v *= 1.0 - xi_eff * dt
        v += (scale * chi) * noise
        return
    raise ValueError(f"driving.type={kind!r} is not allowed; allowed values: none, splitting, "
                     "langevin")

"""Driving effects (the Fokker-Planck part of the BFPE), advanced over one driving step.

Simulation units: m = sigma = 1, n sigma^(d_t-1) = 1, T_ref = 1 (T_wn or T_b of the scene's main
driving), and the step ``dt`` is reduced time dt* = nu_ref dt. Velocities in the state are
multiplied by the scale factor ``scale`` (1 in driven runs), which the drivers take into account.
The engine composes these flows with the collisions by a symmetric (Strang) splitting on the
driving clock ``run.dt_drive`` (see ``docs/dsmc.md``, "Driving").

* Splitting thermostat (thesis Eqs. ``BFPE_epsilon_ST``, ``ST_LE_first``): white-noise kicks,
  integrated exactly over ``dt`` (one Gaussian per component)::

      v <- v + sqrt(nu_wn T_wn (1-eps)/(2m) dt) Y_t,
      w <- w + sqrt(nu_wn T_wn eps d_t/(2 I d_r) dt) Y_r

  i.e. variances (1-eps)/2 dt* and eps d_t/(2 I d_r) dt* in units T_wn = 1, I = kappa/4. The
  translational kicks are drawn with zero sum over the particles (Gaussian conditioned on total
  momentum zero, rescaled by sqrt(N/(N-1)) so each particle keeps the exact variance): the
  centre-of-mass velocity, which collisions conserve, then stays exactly zero. The Gaussians
  are drawn in single precision (the cost of a sub-step is mostly theirs).
* Langevin drag xi(v) = xi0 (1 + gamma m v^2/T_b) with the fluctuation-dissipation noise
  chi^2(v) = 2 T_b xi(v)/m (thesis Eqs. ``LE_NLD``, ``FDT_NLD``, ``eff_LE_Ito``):

  - gamma = 0: the exact Ornstein-Uhlenbeck transition,
    v <- v e^(-xi0 dt) + sqrt(T_b/m (1 - e^(-2 xi0 dt))) Y;
  - gamma > 0: the Ito SDE dv = -xi_eff(v) v dt + chi(v) dW, xi_eff = xi0 (1 - 2 gamma +
    gamma m v^2/T_b), by sub-steps of an exponential integrator with coefficients frozen at a
    predicted mid-point (:func:`quadratic_drag_step`, :func:`quadratic_substeps`; bias measured
    against the step in ``docs/dsmc.md``);
  - ``rotational_bath = true`` (rough particles): the angular velocities get their own linear
    bath, w <- w e^(-xi0 dt) + sqrt(T_b/I (1 - e^(-2 xi0 dt))) Y_r (BFP term
    xi0 d/dw . (w + T_b/I d/dw) f).

  ``xi0`` is given reduced, xi0* = xi0/nu_b.
"""
from __future__ import annotations

import math

import numpy as np

from kinetics_sym.dsmc.scene import Driving

__all__ = ["apply_driving", "default_dt_drive", "drive_rate", "driving_in_sim_units",
           "quadratic_drag_step", "quadratic_substeps"]

#: stationary bias of T per unit (gamma xi0 dt) of :func:`quadratic_drag_step` in the bath alone
#: (measured, docs/dsmc.md), and the bias the sub-steps are chosen for
QUADRATIC_BIAS_COEF = 0.65
QUADRATIC_BIAS_TARGET = 1e-3


def driving_in_sim_units(driving: Driving, T_ref: float) -> Driving:
    """Express a driving in simulation units where the scene's reference temperature is 1."""
    return Driving(type=driving.type, T_wn=driving.T_wn / T_ref, eps=driving.eps,
                   xi0=driving.xi0, gamma=driving.gamma, T_b=driving.T_b / T_ref,
                   rotational_bath=driving.rotational_bath)


#: default driving step of the splitting thermostat, and the cap of xi0 dt_drive for Langevin drag
DT_DRIVE_SPLITTING = 0.25
XI_DT_DRIVE = 0.1


def default_dt_drive(driving: Driving) -> float:
    """Default driving step ``run.dt_drive`` (reduced time t) for a driving in sim units.

    Splitting thermostat: :data:`DT_DRIVE_SPLITTING`; Langevin drag: the same, capped so that
    the drag rate times the step, :func:`drive_rate` dt_drive, is at most :data:`XI_DT_DRIVE`.
    The Strang splitting error of T_st and theta_st is then below 0.2% (docs/dsmc.md).
    """
    rate = drive_rate(driving) if driving.type == "langevin" else 0.0
    return DT_DRIVE_SPLITTING if rate <= 0.0 else min(DT_DRIVE_SPLITTING, XI_DT_DRIVE / rate)


def drive_rate(driving: Driving) -> float:
    """Relaxation rate of the driving alone in units of nu_ref (sim units), for the step rule.

    Splitting thermostat: the heating rate nu_wn = T_wn^(1/2) (no relaxation of its own);
    Langevin: the drag rate xi0 nu_b = xi0 T_b^(1/2) (times 1 + gamma at the thermal speed).
    """
    if driving.type == "splitting":
        return math.sqrt(driving.T_wn)
    if driving.type == "langevin":
        return driving.xi0 * math.sqrt(driving.T_b) * (1.0 + driving.gamma)
    return 0.0


def quadratic_substeps(dt: float, xi0: float, gamma: float) -> int:
    """Sub-steps of :func:`quadratic_drag_step` over ``dt`` (sim units) so that its bath-alone
    bias QUADRATIC_BIAS_COEF gamma xi0 dt/n stays below QUADRATIC_BIAS_TARGET."""
    return max(1, math.ceil(QUADRATIC_BIAS_COEF * gamma * xi0 * dt / QUADRATIC_BIAS_TARGET))


def _normals(rng: np.random.Generator, rows: int, n: int) -> np.ndarray:
    """Standard normals for one driving sub-step, in single precision (24-bit mantissa, far
    below the statistical resolution; 15% cheaper than double, the dominant cost of a sub-step)."""
    return rng.standard_normal((rows, n), dtype=np.float32)


def quadratic_drag_step(v: np.ndarray, dt: float, xi0: float, gamma: float, tb: float,
                        y: np.ndarray, scale: float = 1.0) -> None:
    """One step of the quadratic-drag Langevin dynamics in place (thesis Eqs. ``LE_NLD``,
    ``eff_LE_Ito``).

    Exponential integrator with frozen coefficients: for a frozen drag a and noise b^2 the OU
    transition v e^(-a dt) + b sqrt((1 - e^(-2 a dt))/(2a)) Y is exact. Predictor: coefficients
    frozen at the start with the Ito drag a = xi_eff(v) = xi0 (1 - 2 gamma + gamma v^2/T_b).
    Corrector: the same Gaussians ``y`` with coefficients frozen at the mid-point velocity
    (v + v_pred)/2, where the noise coefficient depends on the noise itself, so the drag is the
    Stratonovich one, xi0 (1 - gamma + gamma v^2/T_b) (the eps = 1/2 case of Eq. ``FDT_NLD``);
    b^2 = chi^2 = 2 T_b xi(v) in both. Exact for gamma = 0. Weak order 1: the stationary bias of
    T in the bath alone is about +0.65 gamma xi0 dt (Euler-Ito: +2.8, frozen at the start only:
    +2.0, in the same units; ``docs/dsmc.md``).
    """
    s2 = scale * scale

    def ou(v2, drag_shift):
        a = xi0 * (1.0 - drag_shift * gamma + gamma * v2 / tb)
        am = np.where(np.abs(a * dt) > 1e-12, a, 1e-12 / dt)
        var = 2.0 * tb * xi0 * (1.0 + gamma * v2 / tb) * (-np.expm1(-2.0 * am * dt)) / (2.0 * am)
        return np.exp(-a * dt), scale * np.sqrt(var)

    e, sd = ou(np.einsum("ij,ij->j", v, v) / s2, 2.0)
    vm = v * (0.5 * (1.0 + e)) + (0.5 * sd) * y  # (v + v_pred)/2
    e, sd = ou(np.einsum("ij,ij->j", vm, vm) / s2, 1.0)
    v *= e
    v += sd * y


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
    inertia = 0.25 * kappa
    if kind == "splitting":
        # nu_wn T_wn: with T_wn in sim units, nu_wn/nu_ref = sqrt(T_wn)
        amp = driving.T_wn ** 1.5 * dt
        rot = driving.eps > 0.0 and w is not None
        trans = driving.eps < 1.0
        n = v.shape[1]
        y = _normals(rng, v.shape[0] * trans + (w.shape[0] if rot else 0), n)
        if trans:
            # zero-sum kicks: Y - mean(Y), rescaled to keep each particle's variance exact;
            # removing the mean of v after the kick does both (the total momentum was zero)
            st = scale * math.sqrt(0.5 * (1.0 - driving.eps) * amp * n / (n - 1.0))
            v += st * y[:v.shape[0]]
            v -= v.mean(axis=1, keepdims=True)
        if rot:
            sr = scale * math.sqrt(0.5 * driving.eps * d_t / (inertia * d_r) * amp)
            w += sr * y[v.shape[0] * trans:]
        return
    if kind == "langevin":
        # time unit 1/nu_ref; xi0 = xi0* nu_b and nu_b/nu_ref = sqrt(T_b)
        xi0 = driving.xi0 * math.sqrt(driving.T_b)
        tb, g = driving.T_b, driving.gamma
        if g == 0.0:
            v *= math.exp(-xi0 * dt)
            v += (scale * math.sqrt(-tb * math.expm1(-2.0 * xi0 * dt))) * _normals(rng, *v.shape)
        else:
            n_sub = quadratic_substeps(dt, xi0, g)
            h = dt / n_sub
            for _ in range(n_sub):
                quadratic_drag_step(v, h, xi0, g, tb, rng.standard_normal(v.shape), scale)
        if driving.rotational_bath and w is not None:
            w *= math.exp(-xi0 * dt)
            w += (scale * math.sqrt(-tb / inertia * math.expm1(-2.0 * xi0 * dt))) * \
                _normals(rng, *w.shape)
        return
    raise ValueError(f"driving.type={kind!r} is not allowed; allowed values: none, splitting, "
                     "langevin")

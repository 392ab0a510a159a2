"""Topic ``driven``: thermostatted steady states and transients (splitting thermostat, drag).

Generated module ``driven_ma.py``, for HD and HS:

* splitting thermostat (Article 6, :mod:`kinetics_sym.derive.splitting`): ``split_theta_st``,
  ``split_P_st`` (= (T_t/T_wn)^(3/2) at the steady state), and the MA right-hand sides
  ``split_rhs_tau``, ``split_rhs_theta`` of d(T/T_wn)/dt* and d theta/dt*, t* = nu_wn t;
* Langevin drag on smooth particles (Articles 1, 4, :mod:`kinetics_sym.derive.drag`; ``HD`` and
  ``HS`` mean d_t = 2 and 3): the affine coefficients ``drag_<scheme>_<f>_<c>`` of the linearised
  equations in x = (T/T_b)^(1/2) (f, c in tau, a2, a3; ``_0`` the constant part) for the schemes
  ``sonine`` and ``sonine_a3``; the Maxwellian approximation is the ``tau_0`` row;
* ``thermal_distance`` (Article 6 Eq. 32, :mod:`kinetics_sym.derive.entropy`).
"""
from __future__ import annotations

from kinetics_sym.codegen import generate_module
from kinetics_sym.derive import drag, entropy, splitting
from kinetics_sym.pipeline.registry import Stages, Topic, register_topic
from kinetics_sym.symbols import alpha, beta, eps, gamma_drag, kappa, tau, theta, xi0

__all__ = ["TOPIC", "build_generated", "NUMERIC_DIMS", "DRAG_SCHEMES"]

NUMERIC_DIMS = ("HD", "HS")
DRAG_SCHEMES = ("sonine", "sonine_a3")
_SPLIT_ARGS = (alpha, beta, kappa, eps)
_DRAG_ARGS = (drag.x_sqrt, alpha, xi0, gamma_drag)


def build_generated(stages: Stages) -> dict[str, str]:
    """``driven_ma.py``."""
    exprs, args, docs = {}, {}, {}
    for dims in NUMERIC_DIMS:
        st = stages.run(f"derive.splitting_steady_ma[{dims}]", splitting.splitting_steady_ma,
                        dims)
        ev = stages.run(f"derive.splitting_evolution[{dims}]", splitting.splitting_evolution,
                        dims, "ma")
        for key in ("theta_st", "P_st"):
            name = f"split_{key}_{dims}"
            exprs[name], args[name] = st[key], _SPLIT_ARGS
            docs[name] = (f"{key} of the splitting thermostat, MA, {dims} (Article 6 Eqs. 26; "
                          "derive.splitting).")
        for key in ("tau", "theta"):
            name = f"split_rhs_{key}_{dims}"
            exprs[name], args[name] = ev[key], (tau, theta) + _SPLIT_ARGS
            docs[name] = (f"d {key}/dt* (t* = nu_wn t) of the splitting thermostat, MA, {dims} "
                          "(Article 6 Eqs. 30).")
        for scheme in DRAG_SCHEMES:
            sysc = stages.run(f"derive.drag_cumulant_system[{dims},{scheme}]",
                              drag.drag_cumulant_system, dims, scheme)
            for key, expr in sysc.items():
                name = f"drag_{scheme}_{key}_{dims}"
                exprs[name], args[name] = expr, _DRAG_ARGS
                docs[name] = (f"Coefficient {key} of the linearised drag equations, scheme "
                              f"{scheme}, d_t of {dims}, at x = (T/T_b)^(1/2) (derive.drag).")
        name = f"thermal_distance_{dims}"
        exprs[name] = stages.run(f"derive.thermal_distance[{dims}]", entropy.thermal_distance,
                                 dims)
        args[name] = (entropy.ratio,)
        docs[name] = (f"Thermal distance D(r), r = T/T_st, {dims} (Article 6 Eq. 32; "
                      "derive.entropy).")
    text = stages.run("codegen.generate_module[driven_ma]", generate_module, exprs, args,
                      title="Driven steady states: splitting thermostat and Langevin drag.",
                      docs=docs, regenerate="python derivations/driven.py")
    return {"driven_ma.py": text}


TOPIC = register_topic(Topic(
    name="driven",
    description=("Driven homogeneous states: splitting thermostat (Article 6: exact energy "
                 "balance, MA steady T_st/T_wn and theta_st) and Langevin drag on smooth "
                 "particles (Articles 1 and 4: BFPE moment equations, MA quartic, Sonine "
                 "(T, a2) and (T, a2, a3) schemes)."),
    build_generated=build_generated,
    generated=("driven_ma.py",),
))

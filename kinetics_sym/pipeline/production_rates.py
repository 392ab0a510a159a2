"""Topic ``production_rates``: MA production rates and theta_HCS.

Generated module ``production_ma.py`` (``zeta_Omega``, ``xi_t``, ``xi_r``, ``zeta`` and
``h_theta`` for HD and HS, thesis Table energy_production_rates and Eq. expr_theta_M), written
through the numerically safe rewrite :func:`kinetics_sym.codegen.rewrite_stable`; tables
``energy_production_rates.{csv,tex}`` (general d_t, d_r and HD, HS) and ``theta_hcs_ma.{csv,tex}``
(theta_HCS on an (alpha, beta) grid, evaluated by the numeric layer).
"""
from __future__ import annotations

from kinetics_sym import tables
from kinetics_sym.codegen import generate_module, rewrite_stable
from kinetics_sym.derive import production
from kinetics_sym.pipeline.registry import Stages, Topic, register_topic
from kinetics_sym.symbols import X, alpha, beta, kappa, theta

__all__ = ["TOPIC", "build_generated", "build_tables", "NUMERIC_DIMS"]

#: geometries with generated NumPy evaluators
NUMERIC_DIMS = ("HD", "HS")
_RATES = ("zeta_Omega", "xi_t", "xi_r", "zeta")
_RATE_ARGS = {"zeta_Omega": (alpha, beta, kappa), "xi_t": (alpha, beta, kappa, theta, X),
              "xi_r": (alpha, beta, kappa, theta, X), "zeta": (alpha, beta, kappa, theta, X),
              "h_theta": (alpha, beta, kappa)}
#: Telescoping anchors of the numerically safe rewrite (see codegen.rewrite_stable): elastic
#: smooth (alpha=1, beta=-1) for the rates, which all vanish there. For h_theta first alpha ->
#: beta (the 1/kappa parts cancel exactly when alpha^2 = beta^2, so the remainder is finite as
#: kappa -> 0 and the divergent part carries the factor beta^2 - alpha^2), then Pidduck beta=1.
_ANCHORS = {"rates": ((alpha, 1), (beta, -1)), "h_theta": ((alpha, beta), (beta, 1))}


def build_generated(stages: Stages) -> dict[str, str]:
    """``production_ma.py``."""
    exprs, docs = {}, {}
    for dims in NUMERIC_DIMS:
        rates = stages.run(f"derive.production_rates_ma[{dims}]", production.production_rates_ma,
                           dims)
        h = stages.run(f"derive.h_theta[{dims}]", production.h_theta, dims)
        for name in _RATES:
            exprs[f"{name}_{dims}"] = rates[name]
            docs[f"{name}_{dims}"] = (f"{name}* for {dims}, MA (thesis Table "
                                      "energy_production_rates).")
        exprs[f"h_theta_{dims}"] = h
        docs[f"h_theta_{dims}"] = f"h_theta for {dims} (thesis Eq. expr_theta_M)."
    safe = stages.run("codegen.rewrite_stable[production]", lambda: {
        k: rewrite_stable(v, _ANCHORS["h_theta" if k.startswith("h_theta") else "rates"])
        for k, v in exprs.items()})
    args = {k: _RATE_ARGS[k.rsplit("_", 1)[0]] for k in exprs}
    text = stages.run("codegen.generate_module[production_ma]", generate_module, safe, args,
                      title="Maxwellian-approximation production rates and h_theta (HD, HS).",
                      docs=docs, regenerate="python derivations/production_rates.py")
    return {"production_ma.py": text}


def build_tables(stages: Stages) -> dict[str, str]:
    """``energy_production_rates.{csv,tex}`` and ``theta_hcs_ma.{csv,tex}``."""
    rates = {d: stages.run(f"derive.production_rates_ma[{d}]", production.production_rates_ma, d)
             for d in ("general", *NUMERIC_DIMS)}
    out = dict(stages.run("tables.energy_production_rates",
                          tables.format_energy_production_rates, rates))
    out.update(stages.run("tables.theta_hcs_ma", tables.format_theta_hcs))
    return out


TOPIC = register_topic(Topic(
    name="production_rates",
    description="MA production rates and theta_HCS (thesis Table energy_production_rates, "
                "Eq. expr_theta_M).",
    build_generated=build_generated,
    build_tables=build_tables,
    generated=("production_ma.py",),
    tables=("energy_production_rates.csv", "energy_production_rates.tex", "theta_hcs_ma.csv",
            "theta_hcs_ma.tex"),
))

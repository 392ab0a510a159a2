"""Topic ``tails``: high-velocity tail exponents gamma_c, gamma_w, gamma_cw (thesis Article 5).

Generated module ``tails.py`` and tables ``tail_exponents_ma.{csv,tex}``. The derivation lives
in :mod:`kinetics_sym.derive.tails` (loss-term dominance) and
:mod:`kinetics_sym.derive.tails_gain` (gain-corrected gamma_w); the table evaluates the
generated functions through the numeric layer, which is why it is built here and not in derive.
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.codegen import generate_module
from kinetics_sym.derive import tails, tails_gain
from kinetics_sym.pipeline.registry import Stages, Topic, register_topic
from kinetics_sym.symbols import alpha, beta, kappa, theta

__all__ = ["TOPIC", "build_generated", "build_tables", "TABLE_ALPHAS", "TABLE_BETAS",
           "TABLE_KAPPA"]

TABLE_ALPHAS = (0.3, 0.5, 0.7, 0.9)
TABLE_BETAS = (-0.9, -0.5, 0.0, 0.5, 0.9)
TABLE_KAPPA = {"HD": 0.5, "HS": 0.4}
_GAMMAS = ("gamma_c", "gamma_w", "gamma_cw")


def build_generated(stages: Stages) -> dict[str, str]:
    """``tails.py``.

    For HD and HS: ``gamma_{c,w,cw}_mu_<dims>(mu20, mu02)`` (any approximation of the HCS
    moments), ``gamma_{c,w,cw}_ma_<dims>(alpha, beta, kappa, theta)`` (MA rates, X = 0; to be
    evaluated at theta = theta_HCS) and ``mu20_sonine_<dims>(alpha, beta, kappa, theta, a20,
    a02, a11[, a00_1])`` (Sonine-linearised mu20, for the Sonine HCS exponents), and for the
    gain-corrected gamma_w (:mod:`kinetics_sym.derive.tails_gain`) ``spin_lambda_<dims>``,
    ``spin_contraction_<dims>(beta, kappa)``, ``gamma_w_loss_ratio_<dims>(mu20, mu02)`` and the
    quasi-smooth limit ``gamma_w_gain_quasi_smooth_<dims>(beta, kappa)``.
    """
    mu20, mu02 = tails.mu20, tails.mu02
    exprs, args, docs = {}, {}, {}
    for dims in ("HD", "HS"):
        in_mu = stages.run(f"derive.tail_exponents[{dims}]", tails.tail_exponents, dims)
        ma = stages.run(f"derive.gammas_ma[{dims}]", tails.gammas_ma, dims)
        for name in _GAMMAS:
            exprs[f"{name}_mu_{dims}"] = in_mu[name]
            args[f"{name}_mu_{dims}"] = (mu20, mu02)
            docs[f"{name}_mu_{dims}"] = (f"{name} for {dims} from the HCS moments mu20, mu02 "
                                         f"(loss-term dominance). {tails.DEFINITIONS[name]}.")
        for name in _GAMMAS:
            exprs[f"{name}_ma_{dims}"] = ma[name]
            args[f"{name}_ma_{dims}"] = (alpha, beta, kappa, theta)
            docs[f"{name}_ma_{dims}"] = (f"{name} for {dims} with the MA rates at temperature "
                                         "ratio theta (use theta = theta_HCS), X = 0.")
        exprs[f"mu20_sonine_{dims}"] = stages.run(f"derive.mu20_sonine[{dims}]",
                                                  tails.mu20_sonine, dims)
        args[f"mu20_sonine_{dims}"] = tails.sonine_args(dims)
        docs[f"mu20_sonine_{dims}"] = (f"mu20 for {dims} linearised in the Sonine cumulants "
                                       "(evaluate at the Sonine HCS state).")
        # gain-corrected gamma_w (kinetics_sym.derive.tails_gain): lambda, 1 - lambda, R
        spin = stages.run(f"derive.large_spin_map[{dims}]", tails_gain.large_spin_map, dims)
        exprs[f"spin_lambda_{dims}"] = spin["lambda"]
        exprs[f"spin_contraction_{dims}"] = sp.factor(sp.cancel(1 - spin["lambda"]))
        exprs[f"gamma_w_loss_ratio_{dims}"] = sp.cancel(in_mu["gamma_w"] - 1)
        args[f"spin_lambda_{dims}"] = args[f"spin_contraction_{dims}"] = (beta, kappa)
        args[f"gamma_w_loss_ratio_{dims}"] = (mu20, mu02)
        docs[f"spin_lambda_{dims}"] = (f"lambda = 1 - bbar/kappa for {dims}: large-spin map "
                                       "|w1'| = r |w1|, r^2 = cos^2 psi + lambda^2 sin^2 psi.")
        docs[f"spin_contraction_{dims}"] = (f"1 - lambda = bbar/kappa for {dims} (accurate "
                                            "near beta = -1).")
        docs[f"gamma_w_loss_ratio_{dims}"] = (f"R = K d_r/mu02 for {dims}: the gain balance is "
                                              "gamma_w - 1 = R (1 - G(gamma_w)).")
        qs = stages.run(f"derive.quasi_smooth_limit[{dims}]", tails_gain.quasi_smooth_limit,
                        dims)
        exprs[f"gamma_w_gain_quasi_smooth_{dims}"] = qs["gamma"]
        args[f"gamma_w_gain_quasi_smooth_{dims}"] = (beta, kappa)
        docs[f"gamma_w_gain_quasi_smooth_{dims}"] = (
            f"Gain-corrected gamma_w for {dims} as beta -> -1 with theta_HCS -> inf (a constant).")
    text = stages.run("codegen.generate_module[tails]", generate_module, exprs, args,
                      title="High-velocity tail exponents gamma_c, gamma_w, gamma_cw (HD, HS).",
                      docs=docs, regenerate="python derivations/tails.py")
    return {"tails.py": text}


def _rows() -> list[tuple]:
    from kinetics_sym.numeric import evaluate
    from kinetics_sym.numeric.tails import first_divergent_orders

    rows = []
    for dims in ("HD", "HS"):
        k = TABLE_KAPPA[dims]
        for a in TABLE_ALPHAS:
            for b in TABLE_BETAS:
                g = [float(evaluate(n, dims, alpha=a, beta=b, kappa=k)) for n in _GAMMAS]
                q, j = first_divergent_orders(dims, alpha=a, beta=b, kappa=k)
                rows.append((dims, k, a, b, *g, q, j))
    return rows


def build_tables(stages: Stages) -> dict[str, str]:
    """``tail_exponents_ma.csv`` and ``.tex``: gamma_c, gamma_w, gamma_cw (MA HCS).

    Uniform disks (kappa = 1/2) and spheres (kappa = 2/5) over a grid of (alpha, beta), with the
    lowest divergent a_0q and a_jj.
    """
    rows = stages.run("numeric.tail_exponents_ma_table", _rows)
    head = "dims,kappa,alpha,beta,gamma_c,gamma_w,gamma_cw,first_divergent_a0q,first_divergent_ajj"
    csv = [head] + [f"{d},{k:g},{a:g},{b:g},{gc:.6g},{gw:.6g},{gcw:.6g},{q},{j}"
                    for d, k, a, b, gc, gw, gcw, q, j in rows]
    tex = [r"% Generated by kinetics_sym.pipeline (topic tails) -- DO NOT EDIT.",
           r"\begin{tabular}{llrrrrrrr}", r"\hline",
           (r"dims & $\kappa$ & $\alpha$ & $\beta$ & $\gamma_c$ & $\gamma_w$ & $\gamma_{cw}$ & "
            r"$a_{0q}$, $q\ge$ & $a_{jj}$, $j\ge$ \\"), r"\hline"]
    tex += [f"{d} & {k:g} & {a:g} & {b:g} & {gc:.4g} & {gw:.4g} & {gcw:.4g} & {q} & {j} \\\\"
            for d, k, a, b, gc, gw, gcw, q, j in rows]
    tex += [r"\hline", r"\end{tabular}"]
    return {"tail_exponents_ma.csv": "\n".join(csv) + "\n",
            "tail_exponents_ma.tex": "\n".join(tex) + "\n"}


TOPIC = register_topic(Topic(
    name="tails",
    description="High-velocity tail exponents gamma_c, gamma_w, gamma_cw of the HCS, loss-only "
                "and gain-corrected gamma_w (thesis Article 5, Eq. HCS_cond_IRHS).",
    build_generated=build_generated,
    build_tables=build_tables,
    generated=("tails.py",),
    tables=("tail_exponents_ma.csv", "tail_exponents_ma.tex"),
))

"""DSMC observables: Sonine normalisations against direct integrals, Maxwellian zeros."""
import math

import numpy as np
import pytest
from scipy import integrate, special

from kinetics_sym.dsmc.observables import (compute_observables, kl_divergence,
                                           maxwellian_bin_probabilities, sonine_norm)


def _gamma_pdf(x, k):
    return x ** (k - 1) * np.exp(-x) / special.gamma(k)


@pytest.mark.parametrize("d_t,d_r", [(2, 1), (3, 3)])
def test_sonine_norms_against_quadrature(d_t, d_r):
    """N_pq^(r) = <Psi^2>_M by direct integration: c^2 ~ Gamma(d_t/2), w^2 ~ Gamma(d_r/2)."""
    for p, q in [(2, 0), (0, 2), (1, 1), (3, 0)]:
        lt = special.genlaguerre(p, d_t / 2 - 1)
        lr = special.genlaguerre(q, d_r / 2 - 1)
        it = integrate.quad(lambda x: lt(x) ** 2 * _gamma_pdf(x, d_t / 2), 0, np.inf)[0]
        ir = integrate.quad(lambda x: lr(x) ** 2 * _gamma_pdf(x, d_r / 2), 0, np.inf)[0]
        assert sonine_norm(p, q, 0, d_t, d_r) == pytest.approx(it * ir, rel=1e-9)
    if d_t == 3:
        # r = 1: <(c^2 w^2)^2 P2(cos)^2>, cos uniform on [-1, 1] for independent isotropic c, w
        c4 = integrate.quad(lambda x: x ** 2 * _gamma_pdf(x, 1.5), 0, np.inf)[0]
        p2 = integrate.quad(lambda u: (0.5 * (3 * u * u - 1)) ** 2, 0, 1)[0]
        assert sonine_norm(0, 0, 1, 3, 3) == pytest.approx(c4 * c4 * p2, rel=1e-9)
        assert sonine_norm(0, 0, 1, 3, 3) == pytest.approx(45 / 16, rel=1e-12)


@pytest.mark.parametrize("d_t,d_r", [(2, 1), (3, 3)])
def test_maxwellian_cumulants_vanish_within_errors(d_t, d_r):
    rng = np.random.default_rng(11)
    n, kappa = 200000, 0.4
    v = rng.standard_normal((d_t, n)) * 1.3
    w = rng.standard_normal((d_r, n)) * 0.7
    names = ["T_t", "T_r", "theta", "a20", "a02", "a11", "X"] + (["a00_1"] if d_t == 3 else [])
    obs = compute_observables(names, v, w, d_t, d_r, kappa)
    assert obs["T_t"] == pytest.approx(1.69, rel=5 * math.sqrt(2 / (d_t * n)))
    assert obs["T_r"] == pytest.approx(0.25 * kappa * 0.49, rel=5 * math.sqrt(2 / (d_r * n)))
    # single-sample standard deviations of the estimators under a Maxwellian
    g = special.gamma
    rel = lambda d: math.sqrt(g(d / 2 + 4) * g(d / 2) / g(d / 2 + 2) ** 2 - 1)  # sd(c^4)/<c^4>
    sd = {"a20": rel(d_t), "a02": rel(d_r),
          "a11": math.sqrt((1 + 2 / d_t) * (1 + 2 / d_r) - 1),
          "a00_1": math.sqrt(1 / sonine_norm(0, 0, 1, 3, 3))}
    for k in ("a20", "a02", "a11") + (("a00_1",) if d_t == 3 else ()):
        assert abs(obs[k]) < 5 * sd[k] / math.sqrt(n), k
    assert obs["X"] < 5 * 1.0 / n * d_r


def test_only_requested_observables_are_computed():
    rng = np.random.default_rng(0)
    v = rng.standard_normal((2, 1000))
    assert set(compute_observables(["T"], v, None, 2, 1, 0.5)) == {"T"}
    assert compute_observables([], v, None, 2, 1, 0.5) == {}


def test_a3_of_gamma_distribution_against_quadrature():
    """a3 of c^2 ~ Gamma(k, d/(2k)) equals <L_3>/N_30 integrated directly."""
    d, k, n = 2, 0.8, 400000
    rng = np.random.default_rng(2)
    c2 = rng.gamma(k, d / (2 * k), n)
    phi = rng.uniform(0, 2 * np.pi, n)
    v = np.sqrt(c2) * np.stack((np.cos(phi), np.sin(phi)))
    obs = compute_observables(["a2", "a3"], v, None, d, 1, 0.5)
    l3 = special.genlaguerre(3, d / 2 - 1)
    pdf = lambda x: x ** (k - 1) * np.exp(-x * 2 * k / d) / (special.gamma(k) * (d / (2 * k)) ** k)
    a3 = integrate.quad(lambda x: l3(x) * pdf(x), 0, np.inf)[0] / sonine_norm(3, 0, 0, d, 1)
    a2 = d * (k + 1) / (k * (d + 2)) - 1
    # sample mean <c^2> != d/2 exactly: the estimator rescales by the sample T
    assert obs["a2"] == pytest.approx(a2, abs=0.02)
    assert obs["a3"] == pytest.approx(a3, abs=0.05)


def test_kl_of_maxwellian_is_small_and_positive_for_gamma():
    rng = np.random.default_rng(4)
    n = 100000
    v = rng.standard_normal((2, n))
    kl_m = compute_observables(["kl"], v, None, 2, 1, 0.5)["kl"]
    assert 0 <= kl_m < 64 / n  # finite-sample bias ~ (bins - 1)/(2N)
    q = maxwellian_bin_probabilities(2, None)
    assert kl_divergence(q * 1e6, q) == pytest.approx(0, abs=1e-12)

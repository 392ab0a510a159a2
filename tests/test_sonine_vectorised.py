"""Vectorised rough Sonine HCS (Article 5 first-order truncation, linear scheme).

The array API must equal elementwise scalar calls, return true roots of the generated theta
balance (checked with independent scipy solvers on the generated right-hand sides), broadcast,
validate its input, and keep the Pidduck point (alpha = beta = 1: theta = 1, cumulants 0) exact.
"""
from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from kinetics_sym.numeric import sonine as ns
from kinetics_sym.numeric import sonine_root as nsr
from kinetics_sym.numeric import MissingValueWarning, evaluate

KAPPA = {"HD": 0.5, "HS": 0.4}
ALPHA = np.array([0.5, 0.7, 0.9, 0.95])
BETA = np.array([-0.5, 0.0, 0.5, 0.9])


def _quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ns.SonineBreakdownWarning)
        return fn(*args, **kw)


def _generated_balance(d, theta, a, b, k):
    """d ln theta/ds with a(theta) from direct calls of the generated linear right-hand sides."""
    funcs = nsr.rhs_functions(d)
    n = len(funcs) - 1
    base = np.array([float(f(a, b, k, theta, *[0.0] * n)) for f in funcs[1:]])
    m = np.empty((n, n))
    for j in range(n):
        e = [0.0] * n
        e[j] = 1.0
        m[:, j] = [float(f(a, b, k, theta, *e)) - base[i] for i, f in enumerate(funcs[1:])]
    cums = np.linalg.solve(m, -base)
    return float(funcs[0](a, b, k, theta, *cums)) / theta, cums


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_array_call_equals_elementwise_scalar_calls(dims):
    k = KAPPA[dims]
    a, b = np.meshgrid(ALPHA, BETA, indexing="ij")
    for name in ("theta",) + ns.cumulant_names(dims):
        fn = getattr(ns, f"{name}_hcs")
        arr = _quiet(fn, dims, alpha=a, beta=b, kappa=k)
        assert arr.shape == a.shape
        scal = np.array([[_quiet(fn, dims, alpha=x, beta=y, kappa=k) for y in BETA]
                         for x in ALPHA])
        np.testing.assert_allclose(arr, scal, rtol=1e-12, atol=1e-300)
    # the registry route is the same function
    th = _quiet(evaluate, "theta_hcs", dims, approx="sonine", alpha=a, beta=b, kappa=k)
    np.testing.assert_array_equal(th, _quiet(ns.theta_hcs, dims, alpha=a, beta=b, kappa=k))


@pytest.mark.parametrize("dims,alpha,beta", [("HD", 0.9, 0.0), ("HD", 0.7, 0.5),
                                             ("HD", 0.5, -0.8), ("HS", 0.9, 0.0),
                                             ("HS", 0.7, -0.5), ("HS", 0.5, 0.9)])
def test_root_is_a_root_of_the_generated_balance(dims, alpha, beta):
    k = KAPPA[dims]
    h = _quiet(ns.hcs_state, dims, alpha=alpha, beta=beta, kappa=k)
    theta = h["theta"]
    # brentq on the directly generated balance, in a small bracket around the returned theta
    t = brentq(lambda x: _generated_balance(dims, x, alpha, beta, k)[0], theta * (1 - 1e-6),
               theta * (1 + 1e-6), xtol=1e-15, rtol=1e-14)
    assert t == pytest.approx(theta, rel=1e-11)
    cums = _generated_balance(dims, theta, alpha, beta, k)[1]
    names = ns.cumulant_names(dims)
    np.testing.assert_allclose([h[n] for n in names], cums, rtol=1e-9, atol=1e-13)
    # fsolve on the full generated linear system from the returned state: already converged
    x0 = np.array([theta] + [h[n] for n in names])

    def g(y):
        return ns.rhs(dims, y, alpha=alpha, beta=beta, kappa=k, variant="linear")
    y = fsolve(g, x0, xtol=1e-14)
    assert np.max(np.abs(g(x0))) < 1e-9
    np.testing.assert_allclose(y, x0, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_laurent_structure_of_the_generated_rhs(dims):
    """Every linear-scheme RHS is affine in the cumulants and a Laurent polynomial in theta
    with powers -2..2: the 5-node coefficients reproduce the generated code off the nodes."""
    rng = np.random.default_rng(3)
    funcs = nsr.rhs_functions(dims)
    n = len(funcs) - 1
    a, b, k = rng.uniform(0.3, 1, 4), rng.uniform(-0.9, 1, 4), rng.uniform(0.1, 1, 4)
    tm = rng.uniform(0.3, 3, 4)
    coef = nsr.laurent_coefficients(dims, a, b, k, tm)
    u = np.exp(rng.uniform(np.log(0.05), np.log(20), (4, 7)))
    cums = rng.uniform(-0.5, 0.5, (4, 7, n))
    pw = u[..., None] ** nsr.POWERS
    for f_i, f in enumerate(funcs):
        direct = f(a[:, None], b[:, None], k[:, None], tm[:, None] * u,
                   *np.moveaxis(cums, 2, 0))
        terms = np.einsum("pcj,pkj->pkc", coef[:, f_i], pw)
        fit = terms[..., 0] + np.einsum("pkc,pkc->pk", terms[..., 1:], cums)
        scale = np.einsum("pcj,pkj->pk", np.abs(coef[:, f_i]), pw)
        assert np.max(np.abs(fit - direct) / scale) < 1e-12


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_three_node_windows_equal_the_five_node_fit(dims):
    """Every right-hand side has a 3-power window (numerator quadratic in theta over a power
    of theta), and its 3-node coefficients equal the full 5-node fit, whose other two
    coefficients vanish, at points other than the probe's."""
    windows = nsr.power_windows(dims)
    assert None not in windows and len(windows) == len(nsr.rhs_functions(dims))
    rng = np.random.default_rng(8)
    a, b, k = rng.uniform(0.2, 1, 5), rng.uniform(-0.9, 1, 5), rng.uniform(0.05, 1, 5)
    tm = rng.uniform(0.2, 5, 5)
    fast = nsr.laurent_coefficients(dims, a, b, k, tm)
    m = len(windows)
    for i, f in enumerate(nsr.rhs_functions(dims)):
        full = nsr._node_fit(f, m, a, b, k, tm, nsr.NODES, nsr._FROM_NODES)
        scale = np.abs(full).max()
        np.testing.assert_allclose(fast[:, i], full, rtol=0, atol=1e-10 * scale)
        outside = np.delete(full, np.s_[windows[i]:windows[i] + 3], axis=-1)
        assert np.abs(outside).max() <= 1e-10 * scale


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_determinant_polynomial_is_the_determinant_and_theta_det_m_b(dims):
    """The Laplace-expanded polynomial of the root scan equals the LAPACK determinant of the
    system at random u, and, by the Schur complement, det M * theta * B of the solve route."""
    rng = np.random.default_rng(5)
    a, b, k = rng.uniform(0.3, 1, 6), rng.uniform(-0.9, 1, 6), rng.uniform(0.1, 1, 6)
    tm = rng.uniform(0.3, 3, 6)
    coef = nsr.laurent_coefficients(dims, a, b, k, tm)
    m = coef.shape[1]
    u = np.exp(rng.uniform(np.log(0.05), np.log(20), 9))
    poly = nsr._horner(nsr.determinant_polynomial(coef), u) / u ** (2 * m)
    g = np.einsum("pfcj,kj->pkfc", coef, u[:, None] ** nsr.POWERS)
    lapack = np.linalg.det(g)
    scale = np.abs(lapack) + np.linalg.norm(g, axis=(-2, -1)) ** m * 1e-3
    assert np.max(np.abs(poly - lapack) / scale) < 1e-10
    bal, _ = nsr.balance(coef, np.broadcast_to(u, (6, u.size)), tm[:, None])
    schur = np.linalg.det(g[..., 1:, 1:]) * tm[:, None] * u * bal
    np.testing.assert_allclose(schur, lapack, rtol=1e-8, atol=1e-10 * np.max(np.abs(lapack)))


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_polynomial_and_lapack_scans_find_the_same_roots(dims):
    """Below POLYNOMIAL_SCAN_MIN points the brackets come from LAPACK determinants on the grid,
    above from the determinant polynomial: the same roots (and the same failures), bit for bit
    apart from rounding, on points that include no-fixed-point cases near beta = -1."""
    rng = np.random.default_rng(11)
    n = nsr.POLYNOMIAL_SCAN_MIN + 16
    a, b, k = rng.uniform(0, 1, n), rng.uniform(-0.99, 1, n), rng.uniform(0.05, 1, n)
    tm = np.asarray(evaluate("theta_hcs", dims, alpha=a, beta=b, kappa=k))
    big_theta, big_cums = nsr.linear_fixed_point(dims, a, b, k, tm)
    small = [nsr.linear_fixed_point(dims, a[i:i + 1], b[i:i + 1], k[i:i + 1], tm[i:i + 1])
             for i in range(n)]
    small_theta = np.array([s[0][0] for s in small])
    small_cums = np.array([s[1][0] for s in small])
    assert np.isnan(big_theta).any() and not np.isnan(big_theta).all()
    np.testing.assert_array_equal(np.isnan(big_theta), np.isnan(small_theta))
    np.testing.assert_allclose(big_theta, small_theta, rtol=1e-12)
    np.testing.assert_allclose(big_cums, small_cums, rtol=1e-9, atol=1e-12)


def test_broadcasting_shapes():
    a = np.array([[0.8], [0.9]])
    b = np.array([0.0, 0.3, 0.6])
    k = np.array([0.3, 0.4, 0.5])
    th = ns.theta_hcs("HS", alpha=a, beta=b, kappa=k)
    assert th.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            assert th[i, j] == pytest.approx(
                ns.theta_hcs("HS", alpha=float(a[i, 0]), beta=float(b[j]), kappa=float(k[j])),
                rel=1e-12)
    assert ns.a20_hcs("HD", alpha=[0.9], beta=0.0, kappa=0.5).shape == (1,)
    assert isinstance(ns.a02_hcs("HD", alpha=0.9, beta=0.0, kappa=0.5), float)
    assert ns.a11_hcs("HD", alpha=np.full((2, 0), 0.9), beta=0.0, kappa=0.5).shape == (2, 0)


@pytest.mark.parametrize("name,kw", [("alpha", {"alpha": 1.5, "beta": 0.0, "kappa": 0.5}),
                                     ("kappa", {"alpha": 0.9, "beta": 0.0, "kappa": 0.0}),
                                     ("beta", {"alpha": 0.9, "beta": -1.0, "kappa": 0.5}),
                                     ("alpha", {"alpha": [0.9, 1.5], "beta": 0.0, "kappa": 0.5}),
                                     ("beta", {"alpha": 0.9, "beta": [0.0, -1.0], "kappa": 0.5})])
def test_bad_input_names_the_parameter(name, kw):
    # out of range always raises; beta = -1 (no rough HCS) raises when strict
    for fn in (ns.theta_hcs, ns.a20_hcs):
        with pytest.raises(ValueError, match=name):
            fn("HD", errors="raise", **kw)
    with pytest.raises(ValueError, match=name):
        ns.hcs_state("HS", **{p: np.ravel(v)[-1] for p, v in kw.items()})


def test_smooth_points_are_nan_with_one_counted_warning():
    with pytest.warns(MissingValueWarning, match=r"a20_hcs: 2 of 3 points are NaN\. no rough "
                      r"Sonine HCS for smooth particles.*2 points, first at alpha=0\.8") as rec:
        a20 = ns.a20_hcs("HD", alpha=[0.9, 0.8, 0.7], beta=[0.0, -1.0, -1.0], kappa=0.5)
    assert len([w for w in rec if issubclass(w.category, MissingValueWarning)]) == 1
    assert np.isnan(a20[1:]).all()
    assert a20[0] == _quiet(ns.a20_hcs, "HD", alpha=0.9, beta=0.0, kappa=0.5)


def test_no_root_names_the_first_failing_point():
    # the linear scheme has no fixed point near theta_MA here (HD, kappa = 1/2)
    kw = {"alpha": [0.9, 0.32, 0.31], "beta": [0.0, -0.55, -0.55], "kappa": 0.5}
    with pytest.raises(ValueError, match=r"fixed point.*alpha=0\.32, beta=-0\.55, kappa=0\.5"):
        ns.theta_hcs("HD", errors="raise", **kw)
    with pytest.warns(MissingValueWarning, match=r"2 of 3 points are NaN\. no Sonine HCS fixed "
                      r"point.*first at alpha=0\.32, beta=-0\.55, kappa=0\.5") as rec:
        th = _quiet(ns.theta_hcs, "HD", **kw)
    assert np.isnan(th[1:]).all() and th[0] == _quiet(ns.theta_hcs, "HD", alpha=0.9, beta=0.0,
                                                       kappa=0.5)
    w = [w.message for w in rec if isinstance(w.message, MissingValueWarning)]
    assert len(w) == 1 and w[0].count == 2 and w[0].size == 3
    with pytest.raises(ValueError, match="fixed point"):   # scalar API: strict as before
        ns.hcs_state("HD", alpha=0.32, beta=-0.55, kappa=0.5)


def test_pidduck_is_exact():
    for dims, k in KAPPA.items():
        h = ns.hcs_state(dims, alpha=1.0, beta=1.0, kappa=k)
        assert h["theta"] == 1.0 and all(h[n] == 0.0 for n in ns.cumulant_names(dims))
        th = ns.theta_hcs(dims, alpha=[1.0, 0.9, 1.0], beta=[1.0, 0.0, 1.0], kappa=k)
        assert th[0] == 1.0 and th[2] == 1.0 and th[1] != 1.0
        assert np.all(ns.a20_hcs(dims, alpha=[1.0, 1.0], beta=1.0, kappa=k) == 0.0)
        assert ns.theta_hcs(dims, alpha=1.0, beta=1.0, kappa=k) == 1.0


def test_fixed_point_quantities_skip_the_jacobian(monkeypatch):
    def no_jacobian(*args, **kw):
        raise AssertionError("the Jacobian is only for hcs_state")

    monkeypatch.setattr(ns, "_jacobian", no_jacobian)
    assert 0.4 < ns.theta_hcs("HD", alpha=0.9, beta=0.0, kappa=0.5) < 0.5
    assert ns.a02_hcs("HS", alpha=[0.9, 0.8], beta=0.0, kappa=0.4).shape == (2,)
    with pytest.raises(AssertionError, match="Jacobian"):
        ns.hcs_state("HD", alpha=0.9, beta=0.0, kappa=0.5)


def test_one_breakdown_warning_per_array_call():
    with pytest.warns(ns.SonineBreakdownWarning, match=r"2 of 3 points.*a02") as rec:
        ns.theta_hcs("HD", alpha=[0.7, 0.9, 0.7], beta=[-0.5, 0.0, -0.5], kappa=0.5)
    assert len([w for w in rec if issubclass(w.category, ns.SonineBreakdownWarning)]) == 1


def test_rhs_takes_stacked_states():
    x = np.array([[0.9, 1.1, 1.3], [0.01, 0.02, -0.01], [0.1, 0.0, 0.2], [0.05, 0.0, 0.0],
                  [0.0, 0.01, 0.02]])
    out = ns.rhs("HS", x, alpha=0.8, beta=0.2, kappa=0.4)
    assert out.shape == (5, 3)
    for j in range(3):
        np.testing.assert_allclose(out[:, j], ns.rhs("HS", list(x[:, j]), alpha=0.8, beta=0.2,
                                                     kappa=0.4), rtol=1e-14, atol=1e-300)
    with pytest.raises(ValueError, match="entries"):
        ns.rhs("HD", [1.0, 0.0], alpha=0.8, beta=0.2, kappa=0.4)

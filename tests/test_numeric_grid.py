"""Whole-grid evaluation: every registered quantity broadcasts; points where a quantity does not
exist are NaN with ONE counted warning per call (errors="raise": ValueError); kappa above the
solid-body limit warns once; approx defaults to the quantity's only approximation."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

from kinetics_sym.model import RANGES, KappaLimitWarning
from kinetics_sym.numeric import QUANTITIES, MissingValueWarning, evaluate, register_quantity
from kinetics_sym.numeric import sonine as ns
from kinetics_sym.numeric.tails import DivergentCumulantWarning

KAPPA = {"HD": 0.5, "HS": 0.4}


def _quiet(fn, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*args, **kw)


def _missing_warnings(record):
    return [w.message for w in record if isinstance(w.message, MissingValueWarning)]


def _typical(name):
    """A value inside the model range of a parameter (kinetics_sym.model.RANGES)."""
    low, high = RANGES[name][:2]
    return (low + high) / 2 if np.isfinite(high) else low + 1.0


@pytest.mark.parametrize("key", sorted(QUANTITIES))
def test_every_quantity_broadcasts_like_scalar_calls(key):
    name, approx = key
    entry = QUANTITIES[key]
    dims = entry.dims[-1]
    grid = {"alpha": np.array([[0.6], [0.8], [0.95]]), "beta": np.array([[0.0, 0.5]]),
            "kappa": KAPPA[dims], "theta": 1.2}
    if not entry.params:
        pytest.skip(f"{name}: its parameters depend on the driving; every driven quantity is "
                    "broadcast-checked in tests/test_driven_numeric.py")
    if not set(entry.params) <= set(grid) | set(RANGES):
        pytest.skip(f"{name}: a required parameter without a model range")
    params = {k: grid[k] if k in grid else _typical(k) for k in entry.params}
    if not any(np.ndim(v) for v in params.values()):   # no alpha/beta: broadcast the first one
        first = entry.params[0]
        params[first] = params[first] * np.array([[0.9], [1.0], [1.1]])
    out = _quiet(evaluate, name, dims, approx=approx, **params)
    shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
    assert isinstance(out, np.ndarray) and out.shape == shape
    for idx in np.ndindex(shape):
        point = {k: float(np.broadcast_to(v, shape)[idx]) for k, v in params.items()}
        scalar = _quiet(evaluate, name, dims, approx=approx, **point)
        assert isinstance(scalar, float)
        np.testing.assert_allclose(out[idx], scalar, rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize("name", ["theta_hcs", "a20_hcs"])
def test_sonine_grid_in_one_call_nan_where_no_fixed_point(name):
    """A 41 x 41 (alpha, beta) grid, HD, kappa = 1/2 (the 201 x 201 one: docs/benchmarks.md)."""
    a, b = np.meshgrid(np.linspace(0, 1, 41), np.linspace(-1, 1, 41), indexing="ij")
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        warnings.simplefilter("ignore", ns.SonineBreakdownWarning)
        out = evaluate(name, "HD", approx="sonine", alpha=a, beta=b, kappa=0.5)
    assert out.shape == a.shape
    (w,) = _missing_warnings(rec)   # one warning for the whole call
    nan = np.isnan(out)
    assert w.count == nan.sum() and w.size == a.size and f"{w.count} of {a.size}" in str(w)
    assert w.reasons[ns.SMOOTH] == 41 and nan[:, 0].all()          # beta = -1: no rough HCS
    assert 0.02 < w.reasons[ns.NO_FIXED_POINT] / a.size < 0.08     # ~4-6 % of the square
    # each NaN point fails alone and strictly; the others equal scalar calls
    rng = np.random.default_rng(3)
    for flag in (True, False):
        for i in rng.choice(np.flatnonzero(nan == flag), 4, replace=False):
            point = {"alpha": float(a.flat[i]), "beta": float(b.flat[i]), "kappa": 0.5}
            if flag:
                with pytest.raises(ValueError, match="no (rough )?Sonine HCS"):
                    evaluate(name, "HD", approx="sonine", errors="raise", **point)
            else:
                assert out.flat[i] == _quiet(evaluate, name, "HD", approx="sonine", **point)
    with pytest.raises(ValueError, match="fixed point|smooth"):
        evaluate(name, "HD", approx="sonine", alpha=a, beta=b, kappa=0.5, errors="raise")


def test_nested_quantities_report_once():
    """gamma_w (Sonine) uses the Sonine HCS: its missing points appear in gamma_w's warning."""
    kw = {"alpha": [0.9, 0.32, 0.9], "beta": [0.0, -0.55, -1.0], "kappa": 0.5}
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        g = evaluate("gamma_w", "HD", approx="sonine", **kw)
    (w,) = _missing_warnings(rec)
    assert w.count == 1 and np.isnan(g[1]) and np.isfinite(g[0]) and g[2] == np.inf
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        g = evaluate("gamma_w", "HD", alpha=[0.5, 1.0], beta=-1.0, kappa=0.5)   # MA
    (w,) = _missing_warnings(rec)
    assert "elastic smooth" in str(w) and w.count == 1 and g[0] == np.inf and np.isnan(g[1])


def test_errors_argument():
    assert np.isnan(_quiet(evaluate, "theta_hcs", "HD", alpha=1.0, beta=-1.0, kappa=0.5))
    with pytest.raises(ValueError, match="elastic smooth.*alpha=1.0, beta=-1.0"):
        evaluate("theta_hcs", "HD", alpha=1.0, beta=-1.0, kappa=0.5, errors="raise")
    with pytest.raises(ValueError, match="errors='ignore' is not allowed; allowed values: nan"):
        evaluate("theta_hcs", "HD", alpha=0.5, beta=0.0, kappa=0.5, errors="ignore")
    with warnings.catch_warnings():   # no missing point: no warning at all
        warnings.simplefilter("error")
        evaluate("theta_hcs", "HD", alpha=[0.5, 1.0], beta=[-1.0, 1.0], kappa=0.5)


@pytest.fixture
def dummy_a22():
    """A cumulant a22 (diverges where gamma_cw <= 3 or gamma_w <= 5) that returns 0."""
    key = ("a22_hcs", "ma")
    assert key not in QUANTITIES
    register_quantity("a22_hcs", params=("alpha", "beta", "kappa"), tags=("cumulant",))(
        lambda dims, *, alpha, beta, kappa: np.zeros(np.broadcast_shapes(
            np.shape(alpha), np.shape(beta), np.shape(kappa))))
    yield
    del QUANTITIES[key]


def test_divergent_cumulant_is_nan_by_the_tails_hook(dummy_a22):
    a, b = np.meshgrid(np.linspace(0.05, 1, 20), np.linspace(-0.95, 1, 14), indexing="ij")
    gw = evaluate("gamma_w", "HD", alpha=a, beta=b, kappa=0.5)
    gcw = evaluate("gamma_cw", "HD", alpha=a, beta=b, kappa=0.5)
    expected = (4 >= gw - 1) | (2 >= gcw - 1)        # <w^4> or <(c^2 w^2)^2> infinite
    assert 0 < expected.sum() < expected.size
    with pytest.warns(DivergentCumulantWarning, match="a22_hcs diverges") as rec:
        out = evaluate("a22_hcs", "HD", alpha=a, beta=b, kappa=0.5)
    assert len(_missing_warnings(rec)) == 1
    np.testing.assert_array_equal(np.isnan(out), expected)
    assert np.all(out[~expected] == 0.0)
    with pytest.raises(ValueError, match="a22_hcs diverges"):
        evaluate("a22_hcs", "HD", alpha=a, beta=b, kappa=0.5, errors="raise")


def test_kappa_above_the_solid_body_limit_warns_once():
    with pytest.warns(KappaLimitWarning, match=r"kappa=5.0 .*solid-body limit 0.666667 for HS"):
        th = evaluate("theta_hcs", "HS", alpha=0.8, beta=0.2, kappa=5.0)
    assert np.isfinite(th)
    with pytest.warns(KappaLimitWarning, match=r"2 of 3 values") as rec:
        _quiet_breakdown = evaluate("a20_hcs", "HD", alpha=0.9, beta=0.0, kappa=[0.5, 1.5, 2.0])
    assert len([w for w in rec if issubclass(w.category, KappaLimitWarning)]) == 1
    assert np.isfinite(_quiet_breakdown).all()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        evaluate("theta_hcs", "HS", alpha=0.8, beta=0.2, kappa=2 / 3)
        evaluate("theta_hcs", "HD", alpha=0.8, beta=0.2, kappa=1.0)


def test_approx_defaults_to_the_only_one():
    kw = {"alpha": 0.9, "beta": 0.0, "kappa": 0.5}
    assert evaluate("a20_hcs", "HD", **kw) == evaluate("a20_hcs", "HD", approx="sonine", **kw)
    assert evaluate("theta_hcs", "HD", **kw) == evaluate("theta_hcs", "HD", approx="ma", **kw)
    assert evaluate("a2_hcs", "HS", alpha=0.7) == ns.a2_hcs("HS", alpha=0.7)
    with pytest.raises(ValueError, match="approx='ma' is not allowed for a20_hcs.*sonine"):
        evaluate("a20_hcs", "HD", approx="ma", **kw)


@pytest.mark.parametrize("dims", ["HD", "HS"])
@pytest.mark.parametrize("variant", ns.SMOOTH_VARIANTS)
def test_smooth_sonine_vectorised_equals_scalar_route(dims, variant):
    a = np.linspace(0.0, 1.0, 23)
    gen = ns._gen()
    for which in ("a2", "a3"):
        arr = getattr(ns, f"{which}_hcs")(dims, alpha=a, variant=variant)
        for x, v in zip(a, arr):
            if which == "a3":
                ref = float(gen.a3_hcs_linear_HD(x) if dims == "HD" else gen.a3_hcs_linear_HS(x))
                ref = ref if variant == "linear" else 0.0
            elif variant != "quadratic_a2":
                ref = float(getattr(gen, f"a2_hcs_{variant}_{dims}")(x))
            else:   # root of c0 + c1 a + c2 a^2 nearest 0, by numpy.roots
                c = [float(getattr(gen, f"a2_quad_c{i}_{dims}")(x)) for i in (2, 1, 0)]
                roots = np.roots(c) if c[0] else np.array([-c[2] / c[1]])
                ref = float(roots[np.argmin(np.abs(roots))].real)
            assert v == pytest.approx(ref, rel=1e-12, abs=1e-15)
    assert ns.a2_hcs(dims, alpha=1.0) == 0.0


def test_quadratic_root_corner_cases():
    root = ns._quadratic_root(np.array([1e-20, 2.0, 1.0, 0.0, 3.0]),
                              np.array([1.0, -3.0, 0.0, 0.0, 2.0]),
                              np.array([1.0, 1.0, 1.0, 0.0, 0.0]))
    assert root[0] == pytest.approx(-1e-20, rel=1e-12)   # no cancellation for tiny c0
    assert root[1] == pytest.approx(1.0)                 # a^2 - 3a + 2: the root nearer 0
    assert np.isnan(root[2])                             # a^2 + 1: no real root
    assert root[3] == 0.0 and root[4] == -1.5            # degenerate and linear

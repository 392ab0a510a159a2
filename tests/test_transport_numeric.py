"""Transport topic: generated evaluators vs the derived expressions, registry/CLI contract,
hard corners against mpmath, and byte-reproducibility of the generated module and tables."""
import functools
import re
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp

from kinetics_sym import numeric
from kinetics_sym.derive.chapman_enskog import TRANSPORT_NAMES, transport_ma
from kinetics_sym.derive.production import theta_hcs_ma
from kinetics_sym.numeric import MissingValueWarning
from kinetics_sym.numeric.transport import COEFFICIENTS, RATES
from kinetics_sym.pipeline import GENERATED_DIR, REPO_TABLES_DIR, build_generated, build_tables
from kinetics_sym.symbols import alpha, beta, kappa, theta

KAPPA = {"HD": 0.5, "HS": 0.4}


@functools.lru_cache(maxsize=None)
def _mp(dims, name):
    args = (alpha, beta, kappa, theta)
    expr = theta_hcs_ma(dims) if name == "theta" else transport_ma(dims)[name]
    return sp.lambdify(args, expr, "mpmath")


def _exact(dims, name, a, b, k, digits=50):
    """The derived expression at theta_HCS, evaluated by mpmath at ``digits`` digits."""
    with mpmath.workdps(digits):
        a, b, k = mpmath.mpf(a), mpmath.mpf(b), mpmath.mpf(k)
        return _mp(dims, name)(a, b, k, _mp(dims, "theta")(a, b, k, 1))


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_registered_quantities_evaluate_the_derived_expressions(dims):
    """Every registered coefficient and rate equals the derived expression (mpmath) at
    theta_HCS, at a generic point; grids broadcast."""
    a, b, k = 0.63, 0.27, KAPPA[dims]
    for name in COEFFICIENTS + RATES:
        got = numeric.evaluate(name, dims, alpha=a, beta=b, kappa=k)
        assert got == pytest.approx(float(_exact(dims, name, a, b, k)), rel=1e-12, abs=1e-14)
    grid = numeric.evaluate("eta", dims, alpha=np.linspace(0.1, 1, 5)[:, None],
                            beta=np.linspace(-0.9, 1, 4)[None, :], kappa=k)
    assert grid.shape == (5, 4) and np.all(np.isfinite(grid))


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_hard_corners_against_mpmath(dims):
    """alpha -> 0, Pidduck, beta -> 1 to machine precision; beta -> -1 (theta_HCS ~ 1e8,
    cancellation inside zeta*) to 1e-7 at 1 + beta = 1e-4 (see docs/transport.md)."""
    k = KAPPA[dims]
    for (a, b), rel in (((1e-6, -0.9), 1e-12), ((0.05, 0.3), 1e-12), ((0.7, 0.9999), 1e-12),
                        ((1.0, 1.0), 1e-12), ((0.9, -0.9999), 1e-7)):
        for name in ("eta", "eta_b", "lambda", "mu", "xi"):
            exact = float(_exact(dims, name, a, b, k))
            got = numeric.evaluate(name, dims, alpha=a, beta=b, kappa=k)
            assert got == pytest.approx(exact, rel=rel, abs=1e-15), (name, a, b)


def test_points_without_hcs_are_nan_with_one_counted_warning():
    with pytest.warns(MissingValueWarning, match=r"2 of 3 points") as rec:
        out = numeric.evaluate("eta", "HD", alpha=np.array([0.5, 0.7, 0.9]),
                               beta=np.array([-1.0, 0.0, -1.0]), kappa=0.5)
    assert np.isnan(out[0]) and np.isnan(out[2]) and np.isfinite(out[1])
    assert sum(isinstance(w.message, MissingValueWarning) for w in rec) == 1
    with pytest.warns(MissingValueWarning):
        assert np.isnan(numeric.evaluate("lambda", "HS", alpha=1.0, beta=-1.0, kappa=0.4))
    with pytest.raises(ValueError, match="elastic smooth"):
        numeric.evaluate("lambda", "HS", alpha=1.0, beta=-1.0, kappa=0.4, errors="raise")
    with pytest.raises(ValueError, match="smooth particles"):
        numeric.evaluate("eta", "HD", alpha=0.5, beta=-1.0, kappa=0.5, errors="raise")
    with pytest.raises(ValueError, match=r"beta=1.5 is out of range"):
        numeric.evaluate("mu", "HS", alpha=0.5, beta=1.5, kappa=0.4)
    with pytest.raises(ValueError, match=r"theta=-1.0 is out of range"):
        numeric.evaluate("nu_tt", "HD", alpha=0.5, beta=0.0, kappa=0.5, theta=-1.0)


def test_cli_eval_transport_coefficient():
    out = subprocess.run([sys.executable, "-m", "kinetics_sym.cli.main", "eval", "eta",
                          "--dims", "HS", "--alpha", "1", "--beta", "1", "--kappa", "0.4"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert float(out.stdout.split()[-1]) == pytest.approx(1.05, rel=1e-12)   # Pidduck
    bad = subprocess.run([sys.executable, "-m", "kinetics_sym.cli.main", "eval", "eta_b",
                          "--dims", "HD", "--alpha", "2", "--beta", "0", "--kappa", "0.5"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "alpha=2.0 is out of range" in bad.stderr


def test_generated_module_and_tables_are_byte_reproducible():
    committed = (GENERATED_DIR / "transport_ma.py").read_text()
    match = re.search(r"^SymPy version: (\S+)$", committed, re.M)
    if match.group(1) == sp.__version__:
        assert build_generated(["transport"])["transport_ma.py"] == committed
    for name, text in build_tables(["transport"]).items():
        assert text == (REPO_TABLES_DIR / name).read_text(), name
    assert {f"{n}_{d}" for n in TRANSPORT_NAMES for d in ("HD", "HS")} <= set(
        re.findall(r"^def (\w+)\(", committed, re.M))

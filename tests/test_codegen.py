"""Code generation layer: printing, CSE, broadcasting, safe rewrites, determinism."""
import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from kinetics_sym.codegen import (
    CodegenError,
    generate_module,
    input_hash,
    print_numpy,
    rewrite_stable,
)
from kinetics_sym.symbols import X, alpha, beta, kappa, theta
from kinetics_sym.testing import assert_sym_equal

ARGS = (alpha, beta, kappa, theta)
TOY = {
    "f": (1 - alpha**2) / (1 + beta) ** 2 * sp.sqrt(kappa) + sp.exp(theta) * sp.log(kappa),
    "g": sp.Rational(2, 3),
    "h": sp.sqrt(2 * sp.pi) * (1 + beta) ** 3 / (kappa * theta) ** sp.Rational(3, 2)
    + sp.Integer(2) ** 70 * alpha / sp.Integer(3) ** 45 + sp.Abs(beta),
    "k": (1 + beta) * sp.sqrt(theta + kappa) / (1 + kappa) + sp.sqrt(theta + kappa) / (1 + kappa),
}


def _load(source: str) -> dict:
    namespace: dict = {}
    exec(compile(source, "<generated>", "exec"), namespace)
    return namespace


@pytest.mark.parametrize("bad", [
    sp.Integral(alpha, alpha), sp.Derivative(sp.Function("u")(alpha), alpha),
    sp.Piecewise((alpha, alpha > 0), (beta, True)), sp.Function("u")(alpha), sp.I * alpha,
    sp.oo * alpha, sp.gamma(alpha), sp.zoo, sp.nan,
])
def test_printer_refuses_what_it_cannot_print(bad):
    with pytest.raises(CodegenError):
        print_numpy(bad)


def test_free_symbol_must_be_an_argument():
    with pytest.raises(CodegenError, match="X"):
        generate_module({"f": alpha + X}, ARGS, title="t")


def test_generated_module_matches_lambdify_and_has_no_sympy():
    src = generate_module(TOY, ARGS, title="toy", docs={"f": "doc of f"})
    assert "import sympy" not in src and "from sympy" not in src
    assert "DO NOT EDIT" in src and f"SymPy version: {sp.__version__}" in src
    ns = _load(src)
    rng = np.random.default_rng(1)
    pts = dict(alpha=rng.uniform(0, 1, 7), beta=rng.uniform(-0.9, 1, 7),
               kappa=rng.uniform(0.1, 1, 7), theta=rng.uniform(0.1, 3, 7))
    for name, expr in TOY.items():
        ref = sp.lambdify(ARGS, expr, "numpy")(*pts.values())
        np.testing.assert_allclose(ns[name](**pts), np.broadcast_to(ref, (7,)), rtol=1e-13)
    assert ns["f"].__doc__ == "doc of f"


def test_broadcasting_and_constant_shapes():
    ns = _load(generate_module(TOY, ARGS, title="toy"))
    out = ns["g"](np.zeros((3, 1)), np.zeros(4), 0.5, 1.0)
    assert out.shape == (3, 4) and out.dtype == float and np.all(out == 2 / 3)
    scalar = ns["f"](0.5, 0.0, 0.5, 1.0)
    assert np.ndim(scalar) == 0
    grid = ns["f"](np.linspace(0, 1, 5)[:, None], np.linspace(-0.5, 1, 3), 0.5, 1.0)
    assert grid.shape == (5, 3)


def test_cse_is_used_and_output_is_deterministic_across_hash_seeds():
    src = generate_module(TOY, ARGS, title="toy")
    assert "_c0 = " in src
    code = ("import sympy as sp; from kinetics_sym.codegen import generate_module;"
            "import tests.test_codegen as t; print(generate_module(t.TOY, t.ARGS, title='toy'),"
            " end='')")
    outs = set()
    for seed in ("1", "2", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        outs.add(subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                text=True, check=True, cwd=os.path.dirname(os.path.dirname(
                                    os.path.abspath(__file__)))).stdout)
    assert outs == {src}


def test_input_hash_tracks_expressions():
    args = {k: ARGS for k in TOY}
    changed = dict(TOY, g=sp.Rational(2, 5))
    assert input_hash(TOY, args) != input_hash(changed, args)
    assert input_hash(TOY, args) == input_hash(dict(TOY), args)


def test_rewrite_stable_is_exact_and_removes_cancellation():
    h = (1 + kappa) ** 2 / (kappa * (1 + beta) ** 2) * (1 - alpha**2 - (1 - beta**2) / 2) - 1
    safe = rewrite_stable(h, [(alpha, 1), (beta, 1)])
    assert_sym_equal(safe, h)
    ns = _load(generate_module({"naive": h, "safe": safe}, (alpha, beta, kappa), title="t"))
    a, b, k = 1 - 1e-9, -1 + 1e-7, 0.5
    exact = h.subs({alpha: sp.Rational(a), beta: sp.Rational(b), kappa: sp.Rational(k)})
    exact = float(sp.N(exact, 40))
    assert abs(ns["safe"](a, b, k) / exact - 1) < 1e-13
    assert abs(ns["naive"](a, b, k) / exact - 1) > 1e-12   # the naive form really loses digits
    assert ns["safe"](1.0, 1.0, k) == -1.0                 # exact at the anchor point

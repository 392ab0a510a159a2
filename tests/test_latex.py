"""Structured LaTeX (kinetics_sym.latex): exact, no longer than the thesis's prints, compiling.

* Every structured form equals the derived expression (assert_sym_equal: exact after
  canonicalisation + rational points); theta_HCS part by part (main line with h_theta as a
  symbol, and h_theta itself), because the canonicaliser does not merge square roots.
* Table energy_production_rates and Eq. expr_theta_M as printed in the thesis (oracles typed
  here, with the X -> theta X misprint of docs/discrepancies.md item 5 corrected) equal the
  derived forms for disks and spheres, and the structured forms have no more operations.
* docs/latex.md carries the operation counts the code computes.
* The .tex tables compile with pdflatex (skipped where pdflatex is not installed).
"""
import re
import shutil
import subprocess
from pathlib import Path

import pytest
import sympy as sp

from kinetics_sym import latex
from kinetics_sym.cli.latex_cmd import (
    derived_expression,
    op_count_markdown,
    op_count_rows,
    structured_form,
)
from kinetics_sym.derive import production
from kinetics_sym.symbols import X, alpha, beta, d_r, d_t, kappa, theta
from kinetics_sym.testing import assert_sym_equal

ROOT = Path(__file__).resolve().parent.parent
RATES = ("zeta_Omega", "xi_t", "xi_r", "zeta")
DIMS = {"general": (d_t, d_r), "HD": (sp.Integer(2), sp.Integer(1)),
        "HS": (sp.Integer(3), sp.Integer(3))}
H = latex.H_THETA


def thesis_printed(dims: str) -> dict:
    """Thesis Table energy_production_rates and Eq. expr_theta_M as printed (unevaluated),
    specialised to ``dims``; X -> theta X in xi_t* and zeta* (docs/discrepancies.md item 5).
    Test oracles only."""
    dt, dr = DIMS[dims]
    with sp.evaluate(False):
        return {
            "zeta_Omega": 2 / dt * (1 + beta) / (1 + kappa),
            "xi_t": (1 - alpha**2) / dt + 2 * dr * kappa * (1 + beta) / (dt**2 * (1 + kappa)**2)
            * ((1 - beta) / 2 * (kappa + theta + theta * X) + 1 - theta - theta * X),
            "xi_r": 2 * kappa * (1 + beta) / (dt * (1 + kappa)**2)
            * ((1 - beta) / (2 * kappa) * (kappa / theta + 1 + X) + 1 - 1 / theta + X),
            "zeta": (1 - alpha**2) / (dt + dr * theta) + (1 - beta**2) / (dt * (1 + kappa))
            * (dr / dt) / (1 + dr * theta / dt) * (kappa + theta + theta * X),
            "h_theta": dt * (1 + kappa)**2 / (2 * dr * kappa * (1 + beta)**2)
            * (1 - alpha**2 - (1 - dr / dt * kappa) / (1 + kappa) * (1 - beta**2))
            + sp.Rational(1, 2) * (1 - dt / dr),
            "theta_main": sp.sqrt(H**2 + dt / dr) + H,
        }


def _assert_structured_equal(form, derived):
    assert form.names == () or all(s.is_Symbol for s, _ in form.names)
    assert_sym_equal(form.value(), derived)


# ------------------------------------------------------------------------------- exactness
@pytest.mark.parametrize("dims", list(DIMS))
@pytest.mark.parametrize("quantity", RATES + ("h_theta", "gamma_c", "gamma_w", "gamma_cw"))
def test_structured_form_equals_derived(quantity, dims):
    form = structured_form(quantity, dims)
    _assert_structured_equal(form, derived_expression(quantity, dims))
    assert form.count_ops() <= sp.count_ops(derived_expression(quantity, dims))


@pytest.mark.parametrize("dims", list(DIMS))
def test_theta_hcs_prints_through_h_theta(dims):
    """theta_HCS = h + sqrt(h^2 + d_t/d_r), h = h_theta printed beside (Eq. expr_theta_M)."""
    form = structured_form("theta_hcs", dims)
    (sym, h_tree), = form.names
    assert sym == H
    h = production.h_theta(dims)
    assert_sym_equal(h_tree.doit(), h)
    dt, dr = DIMS[dims]
    main = form.expr.doit()
    assert_sym_equal(main, H + sp.sqrt(H**2 + dt / dr))
    # the whole, numerically at rational points (square roots: no exact canonical form)
    derived = derived_expression("theta_hcs", dims)
    for point in ({alpha: sp.Rational(1, 3), beta: sp.Rational(-1, 5), kappa: sp.Rational(2, 5)},
                  {alpha: sp.Rational(9, 10), beta: sp.Rational(7, 10), kappa: sp.Rational(1, 2)}):
        point.update({d_t: 3, d_r: 3})
        assert sp.N(form.value().subs(point), 30) == pytest.approx(
            float(sp.N(derived.subs(point), 30)), rel=1e-14)
    tex = form.latex()
    assert tex.startswith(r"h_{\theta} + \sqrt{") and r"h_{\theta}^{2}" in tex.split(",")[0]
    assert r", \quad h_{\theta} = " in tex


def test_equality_check_fails_on_a_wrong_form():
    """Negative control: a structured form off by one coefficient is caught."""
    form = structured_form("xi_t", "HD")
    wrong = latex.Structured(form.expr.doit() + (1 - alpha**2) / 100)
    with pytest.raises(AssertionError):
        _assert_structured_equal(wrong, derived_expression("xi_t", "HD"))


@pytest.mark.parametrize("quantity", ["mu_2_0_0", "a2_hcs",
                                      pytest.param("a20_hcs", marks=pytest.mark.slow)])
def test_other_quantities_structured_exactly(quantity):
    derived = derived_expression(quantity, "HD")
    form = structured_form(quantity, "HD")
    if isinstance(derived, sp.MatrixBase):
        for got, want in zip(form.value(), derived):
            assert_sym_equal(got, want)
    else:
        _assert_structured_equal(form, derived)


@pytest.mark.slow
@pytest.mark.parametrize("quantity,dims", [
    ("mu_2_0_0", "general"), ("mu_4_0_0", "HS"), ("a3_hcs", "general"), ("a2_hcs", "HS"),
    ("theta_hcs_sonine", "HD"), ("a02_hcs", "HS"), ("a11_hcs", "HD"), ("a00_1_hcs", "HS")])
def test_remaining_quantities_structured_exactly(quantity, dims):
    derived = derived_expression(quantity, dims)
    form = structured_form(quantity, dims)
    pairs = zip(form.value(), derived) if isinstance(derived, sp.MatrixBase) else \
        [(form.value(), derived)]
    for got, want in pairs:
        assert_sym_equal(got, want)


def test_epr_2body_rows_are_exact():
    from kinetics_sym.derive.two_body import epr_two_body_table
    from kinetics_sym.tables import structured_epr_row

    for key, expr in epr_two_body_table().items():
        row = structured_epr_row(expr)
        assert_sym_equal(row.value(), expr)
        assert r"\langle\!\langle" in row.latex(), key


# ------------------------------------------------------------------------- physical forms
def test_rates_print_in_physical_combinations():
    assert r"\frac{1 - \alpha^{2}}{d_{t}}" in structured_form("xi_t").latex()
    assert r"\left(1 - \beta^{2}\right)" in structured_form("zeta").latex()
    assert r"\left(1 + \kappa\right)" in structured_form("zeta_Omega").latex()
    h = structured_form("h_theta", "HD").latex()   # the thesis's grouping, found by the search
    assert h.startswith(r"- \frac{1}{2} + ") and r"1 - \alpha^{2}" in h and r"1 - \beta^{2}" in h


def thesis_comparison_lines(dims: str) -> list[str]:
    """Rows "| quantity | dims | structured | thesis printed | thesis evaluated |" of
    docs/latex.md (theta_hcs: main line plus h_theta, for both sides)."""
    printed = thesis_printed(dims)
    lines = []
    for name in RATES + ("h_theta", "theta_hcs"):
        if name == "theta_hcs":
            tp = sp.count_ops(printed["theta_main"]) + sp.count_ops(printed["h_theta"])
            te = (sp.count_ops(printed["theta_main"].doit())
                  + sp.count_ops(printed["h_theta"].doit()))
        else:
            tp, te = sp.count_ops(printed[name]), sp.count_ops(printed[name].doit())
        lines.append(f"| `{name}` | {dims} | {structured_form(name, dims).count_ops()} | {tp} "
                     f"| {te} |")
    return lines


def test_doc_thesis_comparison_is_current():
    doc = (ROOT / "docs" / "latex.md").read_text()
    for dims in DIMS:
        for line in thesis_comparison_lines(dims):
            assert line in doc, f"docs/latex.md is stale: {line!r}"


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_thesis_forms_equal_derived_and_are_not_shorter(dims):
    """Thesis Table energy_production_rates and Eq. expr_theta_M: the printed forms equal the
    derived ones for disks and spheres, and the structured forms are no longer (count_ops of
    the printed tree and of SymPy's evaluation of it)."""
    printed = thesis_printed(dims)
    for name in RATES + ("h_theta",):
        derived = (production.h_theta(dims) if name == "h_theta"
                   else production.production_rates_ma(dims)[name])
        assert_sym_equal(printed[name].doit(), derived)
        ours = structured_form(name, dims).count_ops()
        assert ours <= min(sp.count_ops(printed[name]), sp.count_ops(printed[name].doit())), name
    theirs = min(sp.count_ops(printed["theta_main"]) + sp.count_ops(printed["h_theta"]),
                 sp.count_ops(printed["theta_main"].doit())
                 + sp.count_ops(printed["h_theta"].doit()))
    assert structured_form("theta_hcs", dims).count_ops() <= theirs


# --------------------------------------------------------------------------------- CLI
def test_cli_forms(capsys):
    from kinetics_sym.cli.main import main

    assert main(["latex", "theta_hcs", "--dims", "HD"]) == 0
    assert capsys.readouterr().out.strip() == structured_form("theta_hcs", "HD").latex()
    assert main(["latex", "xi_t", "--dims", "HD", "--form", "expanded"]) == 0
    assert capsys.readouterr().out.strip() == sp.latex(derived_expression("xi_t", "HD"))
    assert main(["latex", "xi_t", "--form", "pretty"]) == 2
    assert "form='pretty'" in capsys.readouterr().err


# --------------------------------------------------------------------------------- docs
def _doc_table() -> str:
    text = (ROOT / "docs" / "latex.md").read_text()
    match = re.search(r"<!-- op-counts:begin -->\n(.*?)<!-- op-counts:end -->", text, re.S)
    assert match, "docs/latex.md lacks the generated op-count table"
    return match.group(1)


def test_doc_op_counts_of_the_printed_rates_are_current():
    rows = [(q, d) for q in RATES + ("h_theta", "theta_hcs") for d in DIMS]
    doc = _doc_table()
    for line in op_count_markdown(rows).splitlines()[2:]:
        assert line in doc, f"docs/latex.md is stale: {line!r} (kinetics-sym latex --op-counts)"


@pytest.mark.slow
def test_doc_op_count_table_is_current():
    assert _doc_table() == op_count_markdown()
    assert all(s <= e for _, _, s, e in op_count_rows())


# ------------------------------------------------------------------------------ pdflatex
@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
def test_tex_tables_compile(tmp_path):
    names = sorted(p.name for p in (ROOT / "tables").glob("*.tex"))
    assert "energy_production_rates.tex" in names and "epr_2body.tex" in names
    for name in names:
        shutil.copy(ROOT / "tables" / name, tmp_path / name)
    body = "\n".join(rf"\input{{{n}}}\clearpage" for n in names)
    (tmp_path / "doc.tex").write_text(
        "\\documentclass{article}\n\\usepackage{amsmath,amssymb}\n"
        "\\usepackage[a3paper,landscape,margin=1cm]{geometry}\n"
        f"\\begin{{document}}\n{body}\n\\end{{document}}\n")
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert (tmp_path / "doc.pdf").stat().st_size > 0


def test_shared_inner_names_are_printed_once():
    """Two named sub-expressions that both use alpha-bar and beta-bar: each definition is
    printed once beside the main line, and the form still evaluates to the expression."""
    abar, bbar = (1 + alpha) / 2, kappa * (1 + beta) / (2 * (1 + kappa))
    nu1 = 5 * abar ** 2 - 7 * bbar * abar + theta
    nu2 = 3 * abar ** 2 - 5 * bbar * abar + kappa
    n1, n2 = sp.symbols("nu_1 nu_2")
    expr = 2 / (nu1 * nu2)
    form = latex.structure(expr, names={n1: nu1, n2: nu2})
    text = form.latex()
    assert text.count(r"\bar{\alpha} = ") == 1 and text.count(r"\bar{\beta} = ") == 1, text
    assert sp.simplify(form.value() - expr) == 0

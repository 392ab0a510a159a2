"""Stability maps over (alpha, beta): classification, committed CSV, the command."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kinetics_sym import evaluate
from kinetics_sym.cli.main import main
from kinetics_sym.stability_maps import (ARTICLE8_POINTS, LABELS, hur_fraction, map_csv,
                                         stability_map, tau_t)

ROOT = Path(__file__).resolve().parents[1]
CODES = {v: k for k, v in LABELS.items()}


def test_committed_csv_regenerates_byte_identical():
    assert map_csv() == (ROOT / "tables" / "stability_maps.csv").read_text()


@pytest.mark.parametrize("alpha, beta, kappa, inside", ARTICLE8_POINTS)
def test_article8_points_inside_and_outside_the_highly_unstable_region(alpha, beta, kappa,
                                                                       inside):
    m = stability_map("HD", alpha, beta, kappa)
    assert (int(m["dominant"]) == CODES["highly_unstable"]) is inside
    assert (float(m["margin"]) < 0) is inside
    assert bool(np.isinf(m["k_par"])) is inside and (float(m["L_c"]) == 0.0) is inside


def test_highly_unstable_region_is_where_lambda_is_below_tau_t_mu():
    # independent route: lambda*, mu*, theta_HCS evaluated directly, sign vs k_par = inf
    a = np.linspace(0.0, 1.0, 15)[:, None]
    b = np.linspace(-0.95, 1.0, 15)[None, :]
    for dims, k in (("HD", 0.5), ("HD", 0.1), ("HS", 0.1)):
        lam = evaluate("lambda", dims, alpha=a, beta=b, kappa=k)
        mu = evaluate("mu", dims, alpha=a, beta=b, kappa=k)
        th = evaluate("theta_hcs", dims, alpha=a, beta=b, kappa=k)
        below = lam < tau_t(dims, th) * mu
        m = stability_map(dims, a, b, k)
        assert below.any() and (~below).any()
        np.testing.assert_array_equal(m["dominant"] == CODES["highly_unstable"], below)
        np.testing.assert_array_equal(np.isinf(m["k_par"]), below)


@pytest.mark.parametrize("dims, alpha, beta, kappa", [
    ("HD", 0.9, 0.0, 0.5), ("HD", 0.5, 0.0, 0.5), ("HS", 0.2, 0.25, 0.5),
    ("HS", 0.8, 0.9, 2 / 3), ("HD", 1.0, 1.0, 0.5)])
def test_dominant_label_agrees_with_direct_wave_numbers(dims, alpha, beta, kappa):
    kp = float(evaluate("k_perp", dims, alpha=alpha, beta=beta, kappa=kappa))
    kl = float(evaluate("k_par", dims, alpha=alpha, beta=beta, kappa=kappa))
    want = ("stable" if kp == kl == 0 else "highly_unstable" if np.isinf(kl)
            else "vortex" if kp > kl else "cluster")
    got = LABELS[int(stability_map(dims, alpha, beta, kappa)["dominant"])]
    assert got == want
    assert {("HD", 0.9, 0.0): "vortex", ("HD", 0.5, 0.0): "cluster",
            ("HS", 0.2, 0.25): "cluster", ("HD", 1.0, 1.0): "stable"}.get(
        (dims, alpha, beta), got) == got


def test_fractions_and_kappa_range():
    frac = hur_fraction("HD", 0.5, n=41)
    assert abs(sum(frac.values()) - 1) < 0.01 and 0.05 < frac["highly_unstable"] < 0.3
    assert hur_fraction("HS", 2 / 3, n=41)["highly_unstable"] == 0.0
    with pytest.raises(ValueError, match="kappa=0.8 is not allowed for HS"):
        stability_map("HS", 0.5, 0.0, 0.8)
    with pytest.raises(ValueError, match="grid=3"):
        hur_fraction("HD", 0.5, n=3)


def test_undefined_without_hcs():
    from kinetics_sym.numeric import MissingValueWarning

    with pytest.warns(MissingValueWarning, match="smooth particles"):
        m = stability_map("HD", np.array([0.5, 0.9]), np.array([-1.0, 0.0]), 0.5)
    assert [LABELS[int(c)] for c in m["dominant"]] == ["undefined", "vortex"]


def test_command_writes_figures_and_csv(tmp_path, capsys):
    figs, tabs = tmp_path / "figs", tmp_path / "tabs"
    args = ["stability-maps", "--out-dir", str(figs), "--tables-dir", str(tabs), "--grid", "9",
            "--quiet"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "HD kappa=0.5:" in out and "HS kappa=0.6667:" in out
    for name in ("stability_maps_hd.png", "stability_maps_hs.png"):
        assert (figs / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tabs / "stability_maps.csv").read_text() == (ROOT / "tables"
                                                         / "stability_maps.csv").read_text()
    assert main(args + ["--dims", "HD"]) == 0
    assert "unchanged" in capsys.readouterr().out


@pytest.mark.parametrize("extra, message", [
    (["--grid", "3"], "grid=3 is not allowed"), (["--grid", "x"], "grid='x' is not allowed")])
def test_command_rejects_bad_input(tmp_path, capsys, extra, message):
    assert main(["stability-maps", "--out-dir", str(tmp_path), "--tables-dir", str(tmp_path),
                 "--quiet"] + extra) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


def test_command_rejects_a_file_as_directory(tmp_path, capsys):
    f = tmp_path / "f"
    f.write_text("")
    assert main(["stability-maps", "--out-dir", str(f), "--quiet"]) == 2
    assert "out-dir=" in capsys.readouterr().err


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_tau_t_is_the_derived_temperature_fraction(dims):
    """The numeric tau_t equals derive.chapman_enskog.temperature_fractions at random theta."""
    import sympy as sp

    from kinetics_sym.derive.chapman_enskog import temperature_fractions
    from kinetics_sym.symbols import theta

    expr = temperature_fractions(dims)[0]
    for th in (sp.Rational(1, 7), sp.Rational(3, 2), sp.Integer(40)):
        assert tau_t(dims, float(th)) == pytest.approx(float(expr.subs(theta, th)), rel=1e-14)

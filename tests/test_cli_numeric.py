"""CLI contract of issue 2 item 6: eval / moment / latex / tables, including every error path."""
import json
import subprocess
import sys

import pytest

from kinetics_sym import numeric
from kinetics_sym.cli.main import main

BASE = ["--dims", "HS", "--alpha", "0.8", "--beta", "0.2", "--kappa", "0.4"]


def _run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_eval_plain_and_json(capsys):
    code, out, _ = _run(["eval", "theta_hcs", *BASE], capsys)
    assert code == 0
    assert float(out) == numeric.theta_hcs("HS", alpha=0.8, beta=0.2, kappa=0.4)
    code, out, _ = _run(["eval", "xi_t", *BASE, "--theta", "1.5", "--X", "0.1", "--json"],
                        capsys)
    record = json.loads(out)
    assert code == 0 and set(record) == {"quantity", "value", "params"}
    assert record["quantity"] == "xi_t"
    assert record["params"] == {"dims": "HS", "approx": "ma", "alpha": 0.8, "beta": 0.2,
                                "kappa": 0.4, "theta": 1.5, "X": 0.1}
    assert record["value"] == numeric.xi_t("HS", alpha=0.8, beta=0.2, kappa=0.4, theta=1.5,
                                           X=0.1)


def test_eval_smooth_limit_prints_inf(capsys):
    code, out, _ = _run(["eval", "theta_hcs", "--dims", "HD", "--alpha", "0.5", "--beta", "-1",
                         "--kappa", "0.5"], capsys)
    assert code == 0 and out.strip() == "inf"


def test_moment_plain_and_json(capsys):
    args = ["moment", "4", "2", "2", *BASE, "--theta", "1.3"]
    code, out, _ = _run(args, capsys)
    ref = numeric.collisional_moment(4, 2, 2, "HS", alpha=0.8, beta=0.2, kappa=0.4, theta=1.3)
    assert code == 0 and float(out) == ref
    code, out, _ = _run(args + ["--json"], capsys)
    record = json.loads(out)
    assert record["value"] == ref and record["params"]["p"] == 4 and record["params"]["r"] == 2


@pytest.mark.parametrize("argv, names", [
    (["eval", "theta_hcs", "--dims", "HS", "--alpha", "1.5", "--beta", "0", "--kappa", "0.4"],
     ["alpha", "[0, 1]"]),
    (["eval", "theta_hcs", "--dims", "HS", "--alpha", "-0.1", "--beta", "0", "--kappa", "0.4"],
     ["alpha", "[0, 1]"]),
    (["eval", "theta_hcs", "--dims", "HS", "--alpha", "0.5", "--beta", "1.2", "--kappa", "0.4"],
     ["beta", "[-1, 1]"]),
    (["eval", "theta_hcs", "--dims", "HS", "--alpha", "0.5", "--beta", "0", "--kappa", "0"],
     ["kappa", "(0, inf)"]),
    (["eval", "theta_hcs", "--dims", "HS", "--alpha", "0.5", "--beta", "0", "--kappa", "-1"],
     ["kappa", "(0, inf)"]),
    (["eval", "xi_r", *BASE, "--theta", "0"], ["theta", "(0, inf)"]),
    (["eval", "xi_r", *BASE], ["theta", "required", "(0, inf)"]),
    (["eval", "zeta", *BASE, "--theta", "1", "--X", "2"], ["X", "[0, 1]"]),
    (["eval", "theta_hcs", "--dims", "XY", "--alpha", "0.5", "--beta", "0", "--kappa", "1"],
     ["dims", "HD, HS"]),
    (["eval", "theta_hcs", "--alpha", "0.5", "--beta", "0", "--kappa", "1"], ["dims"]),
    (["eval", "bogus", *BASE], ["quantity", "theta_hcs"]),
    (["eval", "theta_hcs", "--dims", "HS", "--alpha", "abc", "--beta", "0", "--kappa", "1"],
     ["alpha", "not a number"]),
    (["moment", "-2", "0", "0", *BASE, "--theta", "1"], ["p", ">= 0"]),
    (["moment", "2", "-2", "0", *BASE, "--theta", "1"], ["q", ">= 0"]),
    (["moment", "2", "0", "-1", *BASE, "--theta", "1"], ["r", ">= 0"]),
    (["moment", "3", "0", "0", *BASE, "--theta", "1"], ["p", "even"]),
    (["moment", "8", "0", "0", *BASE, "--theta", "1"], ["p", "0, 2, 4, 6"]),
    (["moment", "2", "0", "0", *BASE, "--theta", "-1"], ["theta", "(0, inf)"]),
    (["moment", "2", "0", "0", *BASE], ["theta", "required"]),
    (["moment", "2", "0", "0", "--dims", "HQ", "--alpha", "1", "--beta", "1", "--kappa", "1",
      "--theta", "1"], ["dims", "HD, HS"]),
    (["moment", "x", "0", "0", *BASE, "--theta", "1"], ["p", "integer"]),
    (["latex", "xi_t", "--dims", "4D"], ["dims", "general, HD, HS"]),
    (["latex", "nothing"], ["quantity", "xi_t"]),
])
def test_bad_input_exits_nonzero_with_one_line(argv, names, capsys):
    code, out, err = _run(argv, capsys)
    assert code != 0 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    for name in names:
        assert name in lines[0], (name, lines[0])


def test_console_script_error_exit_code():
    proc = subprocess.run([sys.executable, "-m", "kinetics_sym.cli.main", "eval", "theta_hcs",
                           "--dims", "HD", "--alpha", "2", "--beta", "0", "--kappa", "1"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "alpha" in proc.stderr


def test_eval_cli_does_not_import_sympy():
    code = ("import sys; from kinetics_sym.cli.main import main;"
            "main(['eval', 'zeta', '--dims', 'HD', '--alpha', '.9', '--beta', '.5',"
            " '--kappa', '.5', '--theta', '1']); assert 'sympy' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)


@pytest.mark.parametrize("quantity", ["xi_t", "theta_hcs", "zeta_Omega"])
def test_latex_prints_the_derived_expression(quantity, capsys):
    import sympy as sp

    from kinetics_sym.cli.latex_cmd import derived_expression

    code, out, _ = _run(["latex", quantity, "--dims", "HD"], capsys)
    assert code == 0
    assert out.strip() == sp.latex(derived_expression(quantity, "HD"))
    code, out, _ = _run(["latex", quantity], capsys)
    assert code == 0 and "d_{t}" in out

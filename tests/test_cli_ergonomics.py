"""CLI/API ergonomics: --approx default, `list`, --help defaults equal code defaults, moments
outside the generated set derived on demand, strict scalar CLI (exit 2 where no value exists)."""
from __future__ import annotations

import argparse
import inspect
import json
import re

import pytest

from kinetics_sym.cli.main import build_parser, main
from kinetics_sym.model import RANGES
from kinetics_sym.numeric import QUANTITIES, evaluate

HD = ["--dims", "HD", "--alpha", "0.9", "--beta", "0", "--kappa", "0.5"]


def _run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_eval_without_approx_uses_the_only_one(capsys):
    code, out, _ = _run(["eval", "a20_hcs", *HD, "--json"], capsys)
    record = json.loads(out)
    assert code == 0 and record["params"]["approx"] == "sonine"
    assert record["value"] == evaluate("a20_hcs", "HD", approx="sonine", alpha=0.9, beta=0.0,
                                       kappa=0.5)
    code, out, _ = _run(["eval", "theta_hcs", *HD, "--json"], capsys)
    assert code == 0 and json.loads(out)["params"]["approx"] == "ma"


@pytest.mark.parametrize("argv, words", [
    (["eval", "theta_hcs", "--approx", "sonine", "--dims", "HD", "--alpha", "0.32", "--beta",
      "-0.55", "--kappa", "0.5"], ["fixed point", "alpha=0.32"]),
    (["eval", "theta_hcs", "--dims", "HD", "--alpha", "1", "--beta", "-1", "--kappa", "0.5"],
     ["elastic smooth"]),
    (["eval", "a20_hcs", "--dims", "HD", "--alpha", "0.9", "--beta", "-1", "--kappa", "0.5"],
     ["smooth particles", "beta = -1"]),
])
def test_scalar_cli_stays_strict(argv, words, capsys):
    code, out, err = _run(argv, capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert all(w in err for w in words), err


def test_kappa_above_limit_evaluates_with_a_warning(capsys):
    with pytest.warns(UserWarning, match="solid-body limit"):
        code, out, _ = _run(["eval", "theta_hcs", "--dims", "HS", "--alpha", "0.8", "--beta",
                             "0.2", "--kappa", "5"], capsys)
    assert code == 0 and float(out) > 0


def test_list_shows_every_quantity(capsys):
    code, out, _ = _run(["list", "--json"], capsys)
    records = json.loads(out)
    assert code == 0 and {(r["name"], r["approx"]) for r in records} == set(QUANTITIES)
    for r in records:
        entry = QUANTITIES[(r["name"], r["approx"])]
        assert r["params"] == {k: RANGES[k][4] for k in entry.params} and r["summary"]
        assert set(r["optional"]) == set(entry.optional)
    sonine = {r["name"]: r for r in records if r["approx"] == "sonine"}
    assert sonine["theta_hcs"]["optional"]["variant"] == {"default": "linear",
                                                          "allowed": ["nonlinear", "linear"]}
    assert sonine["a00_1_hcs"]["dims"] == ["HS"]
    code, text, _ = _run(["list"], capsys)
    assert code == 0 and all(name in text for name, _ in QUANTITIES)
    assert "alpha in [0, 1]" in text and "variant=linear" in text


def _subparsers():
    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices


def _claimed_default(parser, action):
    """The default an option's help text states, as printed by --help (or None)."""
    text = parser._get_formatter()._expand_help(action) if action.help else ""
    m = re.search(r"\(default:? ([^)]*)\)", text) or re.search(r"(\S+) \(default\)", text)
    return None if m is None else m.group(1)


#: (subcommand, dest) -> (function whose keyword default the option stands for, keyword)
def _api_defaults():
    from kinetics_sym.accuracy import accuracy_table
    from kinetics_sym.numeric.sonine import evolve

    return {("eval", "approx"): (evaluate, "approx"), ("evolve", "approx"): (evolve, "approx"),
            ("evolve", "variant"): (evolve, "variant"), ("evolve", "points"): (evolve, "n_points"),
            ("accuracy", "dsmc_sizes"): (accuracy_table, "dsmc_sizes"),
            ("accuracy", "seed"): (accuracy_table, "seed")}


def _as_cli(value):
    return ",".join(map(str, value)) if isinstance(value, tuple) else value


@pytest.mark.parametrize("command", ["eval", "list", "moment", "evolve", "accuracy", "latex"])
def test_help_defaults_are_the_code_defaults(command):
    parser = _subparsers()[command]
    for action in parser._actions:
        claim = _claimed_default(parser, action)
        if claim is not None and action.default is not None:   # the stated value is the default
            assert claim == str(action.default), (command, action.dest, claim, action.default)
    for (cmd, dest), (func, kw) in _api_defaults().items():
        if cmd != command:
            continue
        (action,) = [a for a in parser._actions if a.dest == dest]
        api = inspect.signature(func).parameters[kw].default
        cli = action.default
        assert (None if cli is None else str(cli)) == (None if api is None else str(_as_cli(api)))


def test_help_default_check_catches_a_wrong_claim():
    parser = argparse.ArgumentParser()
    action = parser.add_argument("--variant", default="linear", help="nonlinear (default), linear")
    assert _claimed_default(parser, action) == "nonlinear" != action.default


def test_moment_outside_the_generated_set_is_derived(caplog):
    import subprocess
    import sys

    import sympy as sp

    from kinetics_sym.derive.moments import collisional_moment as derived
    from kinetics_sym.numeric import collisional_moment
    from kinetics_sym.symbols import alpha, beta, kappa, theta

    args = ["moment", "8", "0", "0", "--dims", "HD", "--alpha", "0.8", "--beta", "0.2",
            "--kappa", "0.5", "--theta", "1.3"]
    proc = subprocess.run([sys.executable, "-m", "kinetics_sym.cli.main", *args],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"outside the generated set: derived with SymPy in [\d.]+ s", proc.stderr)
    exact = derived(8, 0, 0, "HD").subs({alpha: sp.Rational(4, 5), beta: sp.Rational(1, 5),
                                         kappa: sp.Rational(1, 2), theta: sp.Rational(13, 10)})
    assert float(proc.stdout) == pytest.approx(float(sp.N(exact, 30)), rel=1e-12)
    # the Python API: same path; the evaluator is then cached in memory (no second message)
    kw = {"alpha": 0.8, "beta": 0.2, "kappa": 0.5, "theta": 1.3}
    with caplog.at_level("WARNING", logger="kinetics_sym"):
        first = collisional_moment(8, 0, 0, "HD", **kw)
        n = len(caplog.records)
        again = collisional_moment(8, 0, 0, "HD", **kw)
    assert first == again == float(proc.stdout) and len(caplog.records) == n <= 1
    # odd r outside the generated set: derived, and zero (c.w is a pseudoscalar)
    assert collisional_moment(0, 0, 3, "HS", alpha=0.8, beta=0.2, kappa=0.4, theta=1.3) == 0.0

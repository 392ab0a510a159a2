"""The accuracy/cost study: the --quick study end to end (the CI check), its table and figure,
the Pareto front, errors against the reference SEM, the flux family, resuming, bad input.
Merging a part of the study into the table: tests/test_accuracy_merge.py."""
import math

import numpy as np
import pandas as pd
import pytest

from kinetics_sym.accuracy import pareto_front
from kinetics_sym.accuracy import reference as refs
from kinetics_sym.accuracy.cases import Case, cases, dsmc_plan
from kinetics_sym.accuracy.pareto import route_summary
from kinetics_sym.accuracy.study import COLUMNS, add_errors, flux_cases, run_study
from kinetics_sym.cli.main import main

ROOT = refs.ROOT


# --------------------------------------------------------------------------- Pareto front
def test_pareto_front_by_hand():
    t = [1.0, 2.0, 3.0, 0.5, 2.0, 4.0, np.nan]
    e = [0.1, 0.05, 0.2, 1.0, 0.05, 0.01, 1e-9]
    # 2 is dominated by 0 and 1; 4 ties 1 (the first index stays); NaN never enters
    assert pareto_front(t, e).tolist() == [3, 0, 1, 5]
    assert pareto_front([], []).tolist() == []
    assert pareto_front([1.0, 1.0], [0.2, 0.1]).tolist() == [1]   # same time: the better one
    assert pareto_front([1.0, 2.0], [0.1, 0.1 * (1 - 1e-12)]).tolist() == [0]   # round-off tie


def test_pareto_front_matches_brute_force():
    rng = np.random.default_rng(7)
    t, e = rng.lognormal(size=60), rng.lognormal(size=60)
    dominated = [any(t[j] <= t[i] and e[j] <= e[i] and (t[j] < t[i] or e[j] < e[i])
                     for j in range(60)) for i in range(60)]
    front = pareto_front(t, e)
    assert set(front) == {i for i in range(60) if not dominated[i]}
    assert np.all(np.diff(t[front]) > 0) and np.all(np.diff(e[front]) < 0)


def test_pareto_front_bad_shapes():
    with pytest.raises(ValueError, match="1-D arrays of one length"):
        pareto_front([1.0, 2.0], [1.0])


# --------------------------------------------------------------------------- errors
def _row(route, value, sem=math.nan, approx="ma"):
    case = Case("hcs", "HD", {"alpha": 0.9, "beta": 0.0, "kappa": 0.5}, ("theta",))
    from kinetics_sym.accuracy.routes import base_row
    return base_row(case, "theta", route, approx, value, sem=sem, wall=1.0)


def test_errors_use_the_reference_sem():
    rows = [_row("MA", 0.47), _row("DSMC N=1e3 x4", 0.44, sem=0.004, approx="dsmc"),
            _row("ODE MA", 0.47 + 1e-12)]
    ref_map = {("hcs_HD_a0.9_b0", "theta"): (0.443, 0.0006, "table")}
    df = add_errors(rows, ref_map)
    assert list(df.columns) == COLUMNS
    ma, ds, ode = df.to_dict("records")
    assert ma["abs_err"] == pytest.approx(0.027) and ma["rel_err"] == pytest.approx(0.027 / 0.443)
    assert ma["err_sem"] == pytest.approx(0.0006)                  # deterministic: ref SEM only
    assert ma["z"] == pytest.approx(0.027 / 0.0006)
    assert ds["err_sem"] == pytest.approx(math.hypot(0.004, 0.0006))
    assert ds["z"] == pytest.approx(-0.003 / math.hypot(0.004, 0.0006))
    assert ode["vs_evaluator"] == pytest.approx(1e-12, abs=1e-15)   # cross-check with MA
    assert math.isnan(ma["vs_evaluator"]) and math.isnan(ds["vs_evaluator"])
    # negative control: without a reference SEM the z-score is not claimed
    df2 = add_errors(rows, {("hcs_HD_a0.9_b0", "theta"): (0.443, math.nan, "fit")})
    assert df2["z"].isna().all() and (df2["abs_err"] > 0).all()


def test_hcs_reference_is_the_validation_table():
    table = pd.read_csv(refs.HCS_TABLE)
    for c in (c for c in cases() if c.family == "hcs"):
        ref = refs.hcs_reference(c)
        row = table[(table.dims == c.dims) & np.isclose(table.alpha, c.params["alpha"])
                    & np.isclose(table.beta, c.params["beta"])].iloc[0]
        assert ref["theta"][:2] == (row.theta_dsmc, row.theta_dsmc_sem)
        assert ref["a20"][:2] == (row.a20_dsmc, row.a20_dsmc_sem)
        assert ref["gamma_w"][0] == row.gamma_w_dsmc_fit and math.isnan(ref["gamma_w"][1])


def test_the_fixed_points_cover_the_hard_cases():
    hcs = [c for c in cases() if c.family == "hcs"]
    for dims in ("HD", "HS"):
        pts = [(c.params["alpha"], c.params["beta"]) for c in hcs if c.dims == dims]
        assert any(b <= -0.9 for _, b in pts) and any(a <= 0.5 for a, _ in pts)
    sizes = {r.N for c in cases() for r in dsmc_plan(c) if r.route != "reference"}
    assert sizes == {1000, 10000, 100000, 1000000}
    assert all(r.N <= 10000 for c in cases(quick=True) for r in dsmc_plan(c, quick=True))


# --------------------------------------------------------------------------- flux family
def test_flux_cases_from_the_long_table(tmp_path, monkeypatch):
    assert flux_cases(tmp_path / "absent.csv") == []
    path = tmp_path / "flux_rates_dsmc.csv"
    path.write_text("dims,kappa,alpha,beta,quantity,dsmc,dsmc_sem,N,replicas,repeats\n"
                    "HD,0.5,0.9,0.0,nu_eta,1.1,0.01,50000,8,2\n"
                    "HD,0.5,0.9,0.0,zeta,0.2,0.001,50000,8,2\n"       # not a rate: left out
                    "HD,0.5,0.9,0.0,nu_rt,,,50000,8,2\n")             # no value: left out
    monkeypatch.setattr(refs, "FLUX_TABLE", path)
    (case,) = flux_cases(path)
    assert case.family == "flux" and case.quantities == ("nu_eta",)
    from kinetics_sym.accuracy.routes import evaluator_rows
    from kinetics_sym.accuracy.study import _reference_map
    rows, _ = evaluator_rows(case, budget=0.0)
    df = add_errors(rows, _reference_map([case], [], tmp_path / "none.csv"))
    assert list(df["route"]) == ["MA", "Sonine"]
    assert (df["ref"] == 1.1).all() and (df["err_sem"] == 0.01).all()
    assert df["ref_source"].iloc[0] == "flux_rates_dsmc.csv (DSMC N=50000 x 8 x 2 repeats, eps -> 0)"
    bad = tmp_path / "bad.csv"
    bad.write_text("dims,alpha\nHD,0.9\n")
    with pytest.raises(ValueError, match="missing column"):
        flux_cases(bad)


# --------------------------------------------------------------------------- quick, end to end
@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("accuracy_quick")
    df = run_study(out, quick=True, table=out / "t.csv", figure=out / "f.png")
    return out, df


def test_quick_study_table(quick):
    out, df = quick
    disk = pd.read_csv(out / "t.csv")
    assert list(disk.columns) == COLUMNS
    routes = set(df["route"])
    assert {"MA", "Sonine", "ODE MA", "ODE Sonine", "derivation MA cold", "derivation MA warm",
            "DSMC N=1e3 x2", "DSMC N=1e4 x1"} <= routes
    assert set(df["quantity"]) >= {"theta", "a20", "a02", "a11", "gamma_w", "T_st", "theta_st",
                                   "a2_st"}
    timed = df[df["route"] != "reference"]
    assert (timed["wall_time_s"].dropna() > 0).all()
    # the independent routes to one theory agree with its evaluator
    derived = df[df["route"].str.startswith(("ODE", "derivation"))]
    assert derived["vs_evaluator"].abs().max() < 1e-8
    # HCS errors are against the validation table, with its SEM
    th = df[(df["quantity"] == "theta") & (df["case"] == "hcs_HD_a0.9_b0")]
    assert (th["ref_sem"] == refs.hcs_reference(cases(quick=True)[0])["theta"][1]).all()
    ma, so = (th[th["route"] == r]["abs_err"].item() for r in ("MA", "Sonine"))
    assert ma > 10 * th["err_sem"].iloc[0] and so < ma     # MA misses theta by ~6 %
    dsmc = df[df["route"].str.startswith("DSMC") & df["family"].isin(["hcs", "flux"])]
    assert np.isfinite(dsmc["value_sem"]).all() and (dsmc["value_sem"] > 0).all()
    # the flux family: MA, Sonine and a DSMC route against tables/flux_rates_dsmc.csv
    flux = df[df["family"] == "flux"]
    assert set(flux["case"]) == {"flux_HD_a0.9_b0"}
    assert {"MA", "Sonine", "DSMC N=1e3 x4", "reference"} <= set(flux["route"])
    assert flux["ref_source"].str.startswith("flux_rates_dsmc.csv").all()
    # the splitting thermostat: Sonine rows, cumulants against tables/splitting_validation.csv
    sp = df[(df["family"] == "splitting") & (df["route"] == "Sonine")]
    assert set(sp["quantity"]) == {"T_st", "theta_st", "a20_st", "a02_st", "a11_st"}
    assert sp[sp["quantity"] == "a02_st"]["ref_source"].item().startswith(
        "splitting_validation.csv")


def test_quick_study_figure_and_front(quick):
    out, df = quick
    assert (out / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    summ = route_summary(df, "theta")
    front = summ[summ["pareto"]]
    assert front["route"].iloc[0] == "MA"                  # the fastest is always on the front
    assert np.all(np.diff(front["error"]) < 0)


def test_quick_study_resumes(quick):
    out, df = quick
    again = run_study(out, quick=True, routes=["dsmc"])
    old = df[df["route"].str.startswith("DSMC")].reset_index(drop=True)
    new = again[again["route"].str.startswith("DSMC")].reset_index(drop=True)
    assert np.array_equal(old["value"].to_numpy(), new["value"].to_numpy())
    assert np.array_equal(old["wall_time_s"].to_numpy(), new["wall_time_s"].to_numpy())


def test_committed_table_has_the_documented_columns():
    path = ROOT / "tables" / "accuracy_cost.csv"
    if not path.exists():
        pytest.skip("tables/accuracy_cost.csv not generated yet")
    df = pd.read_csv(path)
    assert list(df.columns) == COLUMNS
    doc = (ROOT / "docs" / "accuracy.md").read_text()
    assert all(f"`{c}`" in doc for c in COLUMNS)
    ref = df[df["route"] == "reference"]
    assert set(ref["family"]) >= {"hcs", "splitting", "drag"}


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("argv, text", [
    (["--quick"], "--quick is allowed only with --study"),
    (["--study", "--dims", "HD"], "--dims is not allowed"),
    (["--study", "--routes", "evaluator,foo"], "routes="),
    (["--study", "--family", "splitting,foo"], "families=['splitting', 'foo'] is not allowed"),
    (["--family", "flux"], "--family is allowed only with --study"),
    (["--study", "--workers", "0"], "workers=0 is out of range"),
    (["--study", "--workers", "two"], "workers='two' is not an integer"),
    (["--dims", "HD"], "--alpha, --beta, --kappa required"),
])
def test_cli_bad_input_exits_2(argv, text, capsys):
    assert main(["accuracy", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert text in err and "\n" not in err

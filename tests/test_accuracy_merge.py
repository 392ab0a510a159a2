"""A part of the accuracy/cost study merged into the table (``--family``), and the committed rows
of the splitting Sonine and flux relaxation-rate families against the right references."""
import csv
import math

import numpy as np
import pandas as pd
import pytest

from kinetics_sym.accuracy import reference as refs
from kinetics_sym.accuracy.cases import Case, cases
from kinetics_sym.accuracy.merge import merge_csv, route_group
from kinetics_sym.accuracy.routes import evaluator_rows
from kinetics_sym.accuracy.study import add_errors, run_study

TABLE = refs.STUDY_TABLE
HEAD = "case,quantity,route,value,note\n"


# --------------------------------------------------------------------------- merge
def _key(line):
    fields = next(csv.reader([line]))
    return fields[0], fields[9], fields[10]      # case, quantity, route (study.COLUMNS)


def test_merge_csv_by_hand():
    old = (HEAD + "a,x,MA,1.0,\n" + 'a,x,ODE MA,1.00,"slow, but sure"\n'
           + "a,x,reference,0.9,kept\n" + "b,x,MA,2,\n")
    new = (HEAD + "a,x,MA,1.5,refreshed\n"         # a key of the table: replaced in place
           + "a,x,Sonine,1.1,\n"                   # new: after the last evaluator row of a
           + "a,y,ODE Sonine,3,\n"                 # new: after the last ODE row of a
           + "a,x,reference,0.9000001,copied\n"    # a kept key: the table's line wins
           + "c,x,MA,4,\n")                        # a new case: at the end
    merged = merge_csv(old, new, keep=[("a", "x", "reference")])
    assert merged == (HEAD + "a,x,MA,1.5,refreshed\n" + "a,x,Sonine,1.1,\n"
                      + 'a,x,ODE MA,1.00,"slow, but sure"\n' + "a,y,ODE Sonine,3,\n"
                      + "a,x,reference,0.9,kept\n" + "b,x,MA,2,\n" + "c,x,MA,4,\n")
    assert merge_csv(old, HEAD) == old                 # nothing new: the same bytes
    assert merge_csv(merged, new, keep=[("a", "x", "reference")]) == merged   # idempotent
    with pytest.raises(ValueError, match="other columns"):
        merge_csv(old, "case,quantity,route,value\n")
    with pytest.raises(ValueError, match="line 2: 2 fields"):
        merge_csv(HEAD + "a,x\n", HEAD)
    assert [route_group(r) for r in ("MA loss+gain", "ODE Sonine", "derivation MA cold",
                                     "DSMC N=1e3 x4", "reference")] == \
        ["evaluator", "ode", "derivation", "dsmc", "reference"]


def test_family_run_keeps_the_other_rows_byte_stable(tmp_path):
    """The evaluators of the splitting family merged into a copy of the committed table: every
    other line stays as it was, in its order; the references are the table's own rows."""
    if not TABLE.exists():
        pytest.skip("tables/accuracy_cost.csv not generated yet")
    table = tmp_path / "accuracy_cost.csv"
    before = TABLE.read_text()
    table.write_text(before)
    df = run_study(tmp_path / "out", families=["splitting"], routes=["evaluator"], table=table,
                   timing_budget=0.0)
    after = table.read_text().splitlines(keepends=True)
    lines = before.splitlines(keepends=True)[1:]
    ran = {(r.case, r.quantity, r.route) for r in df.itertuples() if r.route != "reference"}
    untouched = [line for line in lines if _key(line) not in ran]
    assert len(untouched) > 400
    assert [line for line in after if line in set(untouched)] == untouched   # same bytes, order
    added = {(r.case, r.quantity, r.route) for r in df.itertuples()} - {_key(x) for x in lines}
    assert len(after) == 1 + len(lines) + len(added)
    new = pd.read_csv(table)
    stored = new[(new["route"] == "reference") & (new["family"] == "splitting")]
    for r in df[df["route"] == "Sonine"].itertuples():
        if r.quantity in ("T_st", "theta_st"):   # the table's own reference rows
            ref = stored[(stored["case"] == r.case) & (stored["quantity"] == r.quantity)]
            assert r.ref == pytest.approx(ref["value"].item(), rel=1e-12)
            assert r.ref_source == ref["ref_source"].item()
    # a rerun of the same part (its rows reused from OUT) leaves the table unchanged
    text = table.read_text()
    run_study(tmp_path / "out", families=["splitting"], routes=["evaluator"], table=table)
    assert table.read_text() == text


# --------------------------------------------------------------------------- Sonine NaN
def test_no_sonine_hcs_is_a_nan_row_with_its_reason():
    case = Case("flux", "HD", {"alpha": 0.9, "beta": -0.9, "kappa": 0.5}, ("nu_eta", "nu_rt"))
    rows, notes = evaluator_rows(case, budget=0.0)
    df = add_errors(rows, {(case.key, "nu_eta"): (1.03, 0.013, "t"),
                           (case.key, "nu_rt"): (2.1, 0.56, "t")})
    so, ma = df[df["route"] == "Sonine"], df[df["route"] == "MA"]
    assert len(so) == 2 and so["value"].isna().all() and so["abs_err"].isna().all()
    assert so["note"].str.contains("no Sonine HCS fixed point").all()
    assert (so["ref"] == [1.03, 2.1]).all()          # the reference is there; the theory is not
    assert np.isfinite(ma["value"]).all() and np.isfinite(ma["abs_err"]).all()
    assert notes == []                                # a missing value, not a missing route


# --------------------------------------------------------------------------- committed rows
@pytest.fixture(scope="module")
def committed():
    if not TABLE.exists():
        pytest.skip("tables/accuracy_cost.csv not generated yet")
    return pd.read_csv(TABLE)


def test_splitting_sonine_rows_against_the_right_reference(committed):
    df = committed[committed["family"] == "splitting"]
    ref_rows = df[df["route"] == "reference"]
    for c in (c for c in cases() if c.family == "splitting"):
        at = df[df["case"] == c.key]
        so = at[at["route"] == "Sonine"].set_index("quantity")
        assert set(so.index) == set(c.quantities)
        ode = at[at["route"] == "ODE Sonine"].set_index("quantity")
        assert np.abs(ode["vs_evaluator"]).max() < 1e-8   # the ODE settles on the evaluator
        val = refs.splitting_reference(c)
        for q in c.quantities:
            if q in ("T_st", "theta_st"):   # the study's own N = 5e4 x 4 reference rows
                r = ref_rows[(ref_rows["case"] == c.key) & (ref_rows["quantity"] == q)]
                assert (so.loc[q, "ref"], so.loc[q, "ref_sem"]) == \
                    (r["value"].item(), r["value_sem"].item())
                assert r["N"].item() == 50000
            elif q in val:                  # tables/splitting_validation.csv
                assert (so.loc[q, "ref"], so.loc[q, "ref_sem"]) == pytest.approx(val[q][:2])
                assert so.loc[q, "ref_source"].startswith("splitting_validation.csv")
            else:                           # not measured there: no error claimed
                assert math.isnan(so.loc[q, "ref"]) and math.isnan(so.loc[q, "abs_err"])
        # the Sonine theory resolves what the MA misses: |z| < 3 against > 4 reference SEMs
        ma = at[at["route"] == "MA"].set_index("quantity")
        for q in ("T_st", "theta_st"):
            assert abs(so.loc[q, "z"]) < 3.0 < 4.0 < abs(ma.loc[q, "z"]), (c.key, q)


def test_flux_rows_against_the_flux_table(committed):
    flux = pd.read_csv(refs.FLUX_TABLE)
    df = committed[committed["family"] == "flux"]
    points = flux.groupby(["dims", "alpha", "beta"]).ngroups
    for route in ("MA", "Sonine", "reference"):
        assert len(df[df["route"] == route]) == 5 * points
    for r in df[df["route"].isin(["MA", "Sonine"])].itertuples():
        hit = flux[(flux["dims"] == r.dims) & np.isclose(flux["alpha"], r.alpha)
                   & np.isclose(flux["beta"], r.beta) & (flux["quantity"] == r.quantity)]
        assert (r.ref, r.ref_sem) == (hit["dsmc"].item(), hit["dsmc_sem"].item())
        if r.route == "MA" or r.beta > -0.5:
            assert np.isfinite(r.value) and np.isfinite(r.z)
        else:   # near beta = -1 there is no Sonine HCS: NaN, with the reason, not dropped
            assert math.isnan(r.value) and math.isnan(r.abs_err)
            assert "no Sonine HCS" in r.note
    # the DSMC routes: the same measurement at N = 1e3, 1e4, 1e5 (x 4 replicas, another seed):
    # independent of the reference and within 3 combined SEMs of it; the SEM falls with N
    # (1/sqrt(10) a step; a 4-replica SEM scatters by ~40%, so the median over the five rates)
    ds = df[df["route"].str.startswith("DSMC")]
    by_n = [ds[ds["N"] == n].set_index("quantity") for n in (1000, 10000, 100000)]
    assert [len(g) for g in by_n] == [5, 5, 5] and set(ds["case"]) == {"flux_HD_a0.9_b0"}
    assert (ds["z"].abs() < 3.0).all()
    for small, big in zip(by_n, by_n[1:]):
        assert (big["value_sem"] / small["value_sem"]).median() < 0.7
    assert (by_n[2]["wall_time_s"] > by_n[0]["wall_time_s"]).all()

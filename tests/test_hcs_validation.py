"""HCS theory vs DSMC (issue 3, item 6): one cheap point in CI, several points in the slow suite.

The full comparison is ``derivations/validate_hcs.py`` (table ``tables/hcs_dsmc_validation.csv``,
notes in ``docs/validation.md``). Error bars are replica SEMs of the HCS-window averages.
"""
import csv
import math
import sys
from pathlib import Path

import pytest

from hcs_runs import hcs_summary, within

from kinetics_sym.dsmc import run_scene
from kinetics_sym.numeric import evaluate

ROOT = Path(__file__).resolve().parent.parent


#: the cheap point: disks at alpha = 0.9, beta = 0, where MA and Sonine are far apart
#: (theta_MA = 0.4695, theta_SA = 0.4461; a20: 0 against -0.0196; a02: 0 against 0.116)
POINT = ("HD", 0.9, 0.0, 0.5)
#: known truncation error of the Sonine theory at POINT (long runs, N = 1e5 x 4, table
#: hcs_dsmc_validation: theta +0.47%, a20 +0.0034, a02 -0.005, a11 -0.005), rounded up; theta
#: relative, the cumulants absolute
SONINE_ALLOWANCE = {"theta": 0.01, "a20": 0.005, "a02": 0.03, "a11": 0.01}
QUANTITIES = tuple(SONINE_ALLOWANCE)


def _prediction(approx: str) -> dict:
    dims, a, b, k = POINT
    p = {"alpha": a, "beta": b, "kappa": k}
    if approx == "ma":  # the Maxwellian approximation: theta_MA and vanishing cumulants
        return {"theta": float(evaluate("theta_hcs", dims, **p)), "a20": 0.0, "a02": 0.0,
                "a11": 0.0}
    out = {"theta": float(evaluate("theta_hcs", dims, approx="sonine", **p))}
    out.update({c: float(evaluate(f"{c}_hcs", dims, approx="sonine", **p))
                for c in QUANTITIES[1:]})
    return out


def _accepted(steady: dict, pred: dict) -> dict:
    """Window check of each quantity: 3 replica SEMs plus the Sonine truncation allowance."""
    out = {}
    for q, allow in SONINE_ALLOWANCE.items():
        allow = allow * abs(pred[q]) if q == "theta" else allow
        out[q] = within(steady[q], pred[q], allow)
    return out


def _point_steady():
    st = hcs_summary(*POINT)["steady"]
    assert all(st[q]["n_records"] >= 4 * 20 for q in QUANTITIES)  # 4 replicas, >= 5 in s
    return st


def test_hcs_cheap_point_against_theory():
    """HD (0.9, 0, kappa 1/2), N = 1e4 x 4 replicas, s <= 20, MSER window: DSMC confirms the
    Sonine theta_HCS, a20, a02 and a11 (thesis Eqs. HCS_SA, Sonine_expansion_IRHS) within 3
    replica SEMs plus the Sonine truncation error measured in the long runs.

    The windows are narrower than half the MA-Sonine gap of every quantity, so the check can
    tell the theories apart; the negative control below feeds it the MA values.
    """
    st = _point_steady()
    sa, ma = _prediction("sonine"), _prediction("ma")
    ok = _accepted(st, sa)
    assert all(ok.values()), (ok, {q: st[q] for q in QUANTITIES}, sa)
    for q in QUANTITIES:
        allow = SONINE_ALLOWANCE[q] * (abs(sa[q]) if q == "theta" else 1.0)
        assert 3 * st[q]["sem"] + allow < 0.5 * abs(sa[q] - ma[q]), q


@pytest.mark.parametrize("q", QUANTITIES)
def test_hcs_cheap_point_rejects_maxwellian_approximation(q):
    """Negative control: the same check fed the MA values (theta_MA, a20 = a02 = a11 = 0)
    rejects each of them."""
    assert not _accepted(_point_steady(), _prediction("ma"))[q]


def test_hcs_cheap_point_reproduces_stored_table():
    """The cheap run (other seed, N = 1e4) reproduces the stored row of the long runs
    (N = 1e5 x 4) within 4 combined SEMs (+0.5% for the finite-N and window differences)."""
    st = _point_steady()
    ref = _stored()[POINT[:3]]
    for q in QUANTITIES:
        m, e = float(ref[f"{q}_dsmc"]), float(ref[f"{q}_dsmc_sem"])
        tol = 4 * math.hypot(e, st[q]["sem"]) + 0.005 * max(1.0, abs(m)) * (q == "theta")
        assert abs(st[q]["mean"] - m) < tol, (q, st[q], m, e)


def _stored():
    with open(ROOT / "tables" / "hcs_dsmc_validation.csv") as fh:
        return {(r["dims"], float(r["alpha"]), float(r["beta"])): r for r in csv.DictReader(fh)}


@pytest.mark.slow
def test_hcs_several_points_reproduce_table_and_ma_bounds(tmp_path):
    """Independent DSMC runs (other seeds, N = 5e4 x 2) reproduce the stored table within 4 SEM
    (+0.5%), the MA theta error stays within the documented range (<= 16%), and, with the Sonine
    quantities, the Sonine theta is closer to DSMC than MA where all |a| < 0.1.
    """
    sys.path.insert(0, str(ROOT / "derivations"))
    import validate_hcs as v

    table = _stored()
    pts = [("HD", 0.9, 0.0), ("HD", 0.5, 0.0), ("HS", 0.7, -0.5), ("HS", 0.9, 0.5)]
    for dims, a, b in pts:
        kappa = v.KAPPA[dims]
        theta_ma = evaluate("theta_hcs", dims, alpha=a, beta=b, kappa=kappa)
        # same HCS window as the table (longer for beta < 0), half the particles, 2 replicas
        run = v.run_for(b, dict(v.FULL, N=50000, replicas=2, workers=1))
        st = run_scene(v.scene_for(dims, a, b, run, seed=7), tmp_path / f"{dims}{a}{b}",
                       progress=False)["steady"]
        ref = table[(dims, a, b)]
        for q in ("theta", "a20", "a02", "a11"):
            m, e = float(ref[f"{q}_dsmc"]), float(ref[f"{q}_dsmc_sem"])
            tol = 4 * math.hypot(e, st[q]["sem"]) + 0.005 * max(1.0, abs(m))
            assert abs(st[q]["mean"] - m) < tol, (dims, a, b, q, st[q], m)
        assert abs(st["theta"]["mean"] / theta_ma - 1) < 0.16
        if all(abs(st[c]["mean"]) < 0.1 for c in ("a20", "a02", "a11")):
            theta_sa = evaluate("theta_hcs", dims, approx="sonine", alpha=a, beta=b, kappa=kappa)
            assert abs(theta_sa - st["theta"]["mean"]) <= abs(theta_ma - st["theta"]["mean"])


def test_validation_script_report_runs_from_stored_results(tmp_path, monkeypatch):
    """The report stage works from the committed raw results and regenerates the committed
    table byte for byte; the stored runs have no bound violations (docs claim 0)."""
    sys.path.insert(0, str(ROOT / "derivations"))
    import json

    import validate_hcs as v

    raw = json.loads(v.RAW.read_text())
    assert len(raw) >= 14
    assert sum(r["bound_violations"] for r in raw.values()) == 0
    rows = v.table_rows(raw)
    v.write_tables(rows, tmp_path / "v.csv", tmp_path / "v.tex")
    assert (tmp_path / "v.csv").read_text() == v.CSV.read_text()
    assert (tmp_path / "v.tex").read_text() == v.TEX.read_text()
    slopes = v.measured_slopes(raw["HD_a0.5_b0"])
    assert slopes["gamma_w"] == pytest.approx(evaluate("gamma_w", "HD", alpha=0.5, beta=0.0,
                                                       kappa=0.5), rel=0.1)

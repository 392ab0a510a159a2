"""HCS theory vs DSMC (issue 3, item 6): one cheap point in CI, several points in the slow suite.

The full comparison is ``derivations/validate_hcs.py`` (table ``tables/hcs_dsmc_validation.csv``,
notes in ``docs/validation.md``). Error bars are replica SEMs of the HCS-window averages.
"""
import csv
import math
import sys
from pathlib import Path

import pytest

from kinetics_sym.dsmc import parse_scene, run_scene
from kinetics_sym.numeric import evaluate, list_quantities

ROOT = Path(__file__).resolve().parent.parent
SONINE = "theta_hcs" in list_quantities("sonine")


def _hcs_dsmc(dims, alpha, beta, kappa, N, replicas, s_max, s_from, out, theta0=1.0, seed=1):
    record = ["theta", "a20", "a02", "a11"] + (["a00_1"] if dims == "HS" else [])
    scene = parse_scene({
        "particles": {"dims": dims, "kappa": kappa},
        "collisions": {"alpha": alpha, "beta": beta},
        "initial": {"type": "maxwellian", "T": 1.0, "theta": theta0},
        "run": {"N": N, "collisions_per_particle": s_max, "seed": seed, "replicas": replicas,
                "workers": 1, "batch_prob": 0.05},
        "observables": {"record": record, "every": 0.25, "steady_from": s_from}})
    return run_scene(scene, out, progress=False)["steady"]


def test_hcs_cheap_point_against_theory(tmp_path):
    """HD, alpha = 0.9, beta = 0.5, kappa = 1/2: N = 2e4, 2 replicas, s <= 10, window s >= 4.

    Started from theta = 1 (MA theta_HCS = 0.790), so the test checks the relaxation too.
    Without the Sonine quantities the reference is the MA theta, with a tolerance set by its known
    error at this point: the long DSMC run (N = 1e5 x 4, table hcs_dsmc_validation) gives
    theta = 0.7701 +- 0.0008, 2.6% below MA; over all validated points with |beta| <= 0.5 and
    alpha = 0.9 the MA error is <= 6%. We require |theta/theta_MA - 1| < 5% + 3 SEM and that MA
    overestimates theta (sign of the non-Gaussian correction). With the Sonine quantities the
    reference is the Sonine theta (1.5% + 3 SEM) and the Sonine a20, a02, a11 (3 SEM plus
    0.01, 0.03, 0.02: the size of the truncation error expected at these small cumulants).
    """
    p = {"alpha": 0.9, "beta": 0.5, "kappa": 0.5}
    st = _hcs_dsmc("HD", N=20000, replicas=2, s_max=10.0, s_from=4.0, out=tmp_path, **p)
    theta, sem = st["theta"]["mean"], st["theta"]["sem"]
    theta_ma = evaluate("theta_hcs", "HD", **p)
    assert abs(theta / theta_ma - 1) < 0.05 + 3 * sem / theta_ma
    assert theta < theta_ma + 3 * sem
    # cumulants: small and of the signs of the long run (a20 < 0 < a11, a02)
    assert -0.04 < st["a20"]["mean"] < 0.0 + 3 * st["a20"]["sem"]
    # a02 is a mean of w^4: rare particles that have not collided for long keep their spin
    # while the gas cools (the algebraic w tail), so its spread is heavy-tailed; bound it by
    # its replica SEM rather than by a fixed interval
    assert 0.0 < st["a11"]["mean"] < 0.08
    assert 0.0 < st["a02"]["mean"] and st["a02"]["mean"] - 3 * st["a02"]["sem"] < 0.15
    if SONINE:
        theta_sa = evaluate("theta_hcs", "HD", approx="sonine", **p)
        assert abs(theta / theta_sa - 1) < 0.015 + 3 * sem / theta_sa
        for c, tol in (("a20", 0.01), ("a02", 0.03), ("a11", 0.02)):
            pred = evaluate(f"{c}_hcs", "HD", approx="sonine", **p)
            assert abs(st[c]["mean"] - pred) < tol + 3 * st[c]["sem"], c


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
        if SONINE and all(abs(st[c]["mean"]) < 0.1 for c in ("a20", "a02", "a11")):
            theta_sa = evaluate("theta_hcs", dims, approx="sonine", alpha=a, beta=b, kappa=kappa)
            assert abs(theta_sa - st["theta"]["mean"]) <= abs(theta_ma - st["theta"]["mean"])


def test_validation_script_report_runs_from_stored_results(tmp_path, monkeypatch):
    """The report stage (tables + figures) works from the committed raw results."""
    sys.path.insert(0, str(ROOT / "derivations"))
    import json

    import validate_hcs as v

    raw = json.loads(v.RAW.read_text())
    # rare bound violations (docs/dsmc.md): 6 in ~1.2e8 collisions; require a rate < 1e-6
    collisions = sum(r["run"]["N"] * r["run"]["s_max"] * r["run"]["replicas"] for r in raw.values())
    assert len(raw) >= 14
    assert sum(r["bound_violations"] for r in raw.values()) < 1e-6 * collisions
    rows = v.table_rows(raw)
    v.write_tables(rows, tmp_path / "v.csv", tmp_path / "v.tex")
    assert (tmp_path / "v.csv").read_text().count("\n") == len(raw) + 1
    slopes = v.measured_slopes(raw["HD_a0.5_b0"])
    assert slopes["gamma_w"] == pytest.approx(evaluate("gamma_w", "HD", alpha=0.5, beta=0.0,
                                                       kappa=0.5), rel=0.1)

"""accuracy_table: MA / Sonine / DSMC rows, timings, and the MA -> Sonine improvement (fast)."""
import math

import pytest

from kinetics_sym.accuracy import accuracy_table, reference_path
from kinetics_sym.cli.main import main

pytestmark = pytest.mark.skipif(not reference_path().exists(),
                                reason="tables/hcs_dsmc_validation.csv not available")


@pytest.fixture(scope="module")
def table():
    return accuracy_table("HD", 0.9, 0.0, 0.5, dsmc_sizes=(1000,), time_budget=0.5,
                          collisions_per_particle=12, steady_from=8)


def test_rows_and_times(table):
    assert list(table["method"]) == ["MA", "Sonine", "DSMC N=1000"]
    assert (table["wall_time_s"] > 0).all()
    ma, so, ds = table["wall_time_s"]
    assert ma < 1e-2                       # MA: closed form, well under a millisecond or so
    assert so < 30.0                       # Sonine: a root search (about a second here)
    assert ds > ma                         # DSMC, even at N=1000, costs more than MA
    assert table.loc[0, "a20"] == 0.0      # MA has a20 = 0 by construction


def test_sonine_beats_ma_on_theta(table):
    ref = table.loc[0, "theta_ref"]
    assert ref == pytest.approx(0.4432, abs=2e-3)
    assert table.loc[0, "theta_ref_sem"] < 2e-3
    ma, so = table.loc[0, "theta_abs_err"], table.loc[1, "theta_abs_err"]
    # physical statement: MA misses the DSMC theta by > 5 %, the Sonine theta is within 1 %
    assert ma > 0.05 * ref and so < 0.01 * ref
    assert so < ma
    assert math.isclose(table.loc[1, "theta_rel_err"], so / ref)


def test_unknown_point_lists_available():
    with pytest.raises(ValueError, match="available points: .*HD, kappa=0.5, alpha=0.9, beta=0"):
        accuracy_table("HD", 0.8, 0.0, 0.5, dsmc_sizes=())


def test_cli_bad_alpha_exits_2(capsys):
    rc = main(["accuracy", "--dims", "HD", "--alpha", "1.5", "--beta", "0", "--kappa", "0.5"])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.strip().count("\n") == 0 and "alpha=1.5" in err

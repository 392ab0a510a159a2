"""DSMC in hard cases: long strong cooling, alpha -> 0, beta -> -1, alpha -> 1, N = 2, no
observables; the order-free wave test; the detected steady window (MSER-5, tau_int)."""
import math

import numpy as np
import pandas as pd
import pytest

from kinetics_sym.dsmc import parse_scene, run_scene
from kinetics_sym.dsmc.collisions import first_slots
from kinetics_sym.dsmc.steady import (integrated_autocorrelation_time, mser_truncation,
                                      steady_statistics)


def _free(tmp_path, name, alpha, beta=-1.0, N=1000, s=10.0, record=("T",), every=1.0,
          batch_prob=0.2, replicas=1, theta=1.0, kappa=0.5, seed=1):
    raw = {"particles": {"dims": "HD", "kappa": kappa},
           "collisions": {"alpha": alpha, "beta": beta},
           "initial": {"type": "maxwellian", "T": 1.0, "theta": theta},
           "run": {"N": N, "collisions_per_particle": s, "seed": seed, "replicas": replicas,
                   "workers": 1, "batch_prob": batch_prob},
           "observables": {"record": list(record), "every": every}}
    out = tmp_path / name
    summary = run_scene(parse_scene(raw), out, progress=False)
    return summary, pd.read_csv(out / "timeseries.csv"), pd.read_csv(out / "rescalings.csv")


def _zeta_from_T(df, s_from):
    h = df[df["s"] >= s_from]
    return -np.polyfit(h["s"], np.log(h["T"]), 1)[0] / 2


def test_long_strong_cooling_keeps_acceptance_and_removes_drift(tmp_path):
    """Smooth disks, alpha = 0.1, to s = 300 (T falls by e^-297): the cost per collision stays
    that of a short run.

    Without the drift removal the round-off momentum grows like exp(zeta* s) relative to the
    thermal speed, dominates max|v| after s ~ 75, and the acceptance collapses (a run to s = 100
    did not finish in 10 min, against 8 s for s = 300 with the removal). Throughput is tracked
    here by the candidate events per accepted collision (deterministic given the seed, so the
    check is not a timed test): it must stay within 2x of a run to s = 10. Wall-clock rates are
    measured in benchmarks/bench_dsmc.py, not here.
    """
    short, _, _ = _free(tmp_path, "short", 0.1, s=10.0, every=5.0)
    long_, df, resc = _free(tmp_path, "long", 0.1, s=300.0, every=5.0)
    assert 300.0 <= long_["final"]["s"] < 300.2  # ends with the step that crosses s = 300
    assert long_["acceptance_ratio"] > 0.5 * short["acceptance_ratio"]
    # the drift removed at each rescale stays at round-off, relative to the thermal speed
    assert long_["max_drift"] < 1e-12
    assert resc["drift"].max() == long_["max_drift"]
    assert len(resc) >= 500  # every 0.5 in s (after the step that crosses it)
    # bookkeeping: T(s) from the recorded factors is Haff's law with zeta* near its MA value
    # (1 - alpha^2)/2 (the Sonine correction 1 + 3 a2/16 raises it by a few percent)
    zeta = _zeta_from_T(df, 20.0)
    assert 0.495 < zeta < 0.495 * 1.15
    assert np.all(np.isfinite(df["T"])) and df["T"].iloc[-1] > 0
    assert long_["bound_violations"] == 0


def test_alpha_005_bookkeeping(tmp_path):
    """alpha = 0.05 (nearly sticky normal collisions): s exact, t finite and increasing, energy
    loss per s at the MA rate within 15%, acceptance steady, no drift, no violations."""
    summ, df, resc = _free(tmp_path, "a005", 0.05, N=1000, s=60.0, record=("T", "a2"),
                           every=2.0)
    assert np.all(np.diff(df["t"]) > 0) and np.all(np.isfinite(df["t"]))
    assert 60.0 <= summ["final"]["s"] < 60.2
    zeta_ma = (1 - 0.05 ** 2) / 2
    assert zeta_ma < _zeta_from_T(df, 10.0) < 1.15 * zeta_ma
    first, last = df["a2"].iloc[1:10].mean(), df["a2"].iloc[-10:].mean()
    assert abs(first - last) < 0.2 and 0.0 < last < 0.5  # HCS a2 > 0, no runaway
    assert summ["max_drift"] < 1e-12 and summ["bound_violations"] == 0
    assert summ["acceptance_ratio"] > 0.1


@pytest.mark.parametrize("k", [6, 12])
def test_near_elastic_energy_loss_is_resolved(tmp_path, k):
    """alpha = 1 - 10^-k, smooth: T(s) = exp(-2 zeta* s) with zeta* = (1 - alpha^2)/2 within
    5%, although T changes by only 4e-(k+1) over the run: round-off adds no energy drift."""
    alpha = 1.0 - 10.0 ** -k
    summ, df, _ = _free(tmp_path, f"el{k}", alpha, N=2000, s=10.0, record=("T", "a2"))
    zeta = (1 - alpha ** 2) / 2
    loss = 1.0 - df["T"].iloc[-1] / df["T"].iloc[0]
    assert loss == pytest.approx(1.0 - math.exp(-2 * zeta * 10.0), rel=0.05)
    assert summ["max_drift"] < 1e-12


def test_quasi_smooth_theta_grows_without_bound(tmp_path):
    """beta = -1 + 1e-4: rotations are nearly decoupled, theta_HCS (MA) ~ 1e7. Starting from
    theta = 1, T_t cools at the smooth rate while T_r barely changes, so theta grows like
    exp(2 zeta* s) with zeta* = (1 - alpha^2)/2 (x 440 by s = 12); everything stays finite."""
    alpha = 0.7
    summ, df, _ = _free(tmp_path, "qs", alpha, beta=-1 + 1e-4, N=2000, s=12.0,
                        record=("T", "theta", "a20", "a02"))
    th = df["theta"].to_numpy()
    assert np.all(np.isfinite(df.to_numpy()))
    assert np.all(np.diff(th) > 0) and th[-1] > 300
    rate = np.polyfit(df["s"][4:], np.log(th[4:]), 1)[0] / 2
    assert rate == pytest.approx((1 - alpha ** 2) / 2, rel=0.15)
    assert summ["bound_violations"] == 0 and summ["max_drift"] < 1e-12


@pytest.mark.parametrize("beta", [-1.0, 0.0])
def test_two_particles(tmp_path, beta):
    """N = 2: v_1 = -v_2 at all times, so every event is accepted, c^2 = 1 for both particles
    and a20 = -1/2 exactly (<c^4> = 1 against d_t(d_t+2)/4 = 2); a11 = 0 exactly (rough)."""
    rec = ("T", "a20") if beta == -1.0 else ("T", "a20", "a11", "theta")
    summ, df, _ = _free(tmp_path, f"n2{beta}", 0.8, beta=beta, N=2, s=20.0, record=rec)
    assert summ["final"]["s"] == 20.0
    assert summ["acceptance_ratio"] == 1.0
    np.testing.assert_allclose(df["a20"], -0.5, atol=1e-12)
    if beta != -1.0:
        np.testing.assert_allclose(df["a11"], 0.0, atol=1e-9)
        # w1 - w2 is untouched by the rule (only S12 enters), so theta grows to the round-off
        # floor instead of reaching an HCS
        assert df["theta"].iloc[-1] > 1e3
    assert np.all(np.isfinite(df.to_numpy())) and np.all(np.diff(df["T"]) < 0)


def test_scene_with_every_observable_off(tmp_path):
    """record = []: the run still counts s and t, writes s, t records, and has no steady."""
    summ, df, resc = _free(tmp_path, "none", 0.9, beta=0.0, N=500, s=3.0, record=())
    assert list(df.columns) == ["s", "t"] and len(df) == 4
    assert summ["steady"] == {} and 3.0 <= summ["final"]["s"] < 3.2
    assert len(resc) >= 6


def test_first_slots_is_order_free():
    """stamp[p] = first slot naming p, for any visiting order of repeated indices."""
    rng = np.random.default_rng(0)
    flat = rng.integers(0, 50, 400)
    slots = np.arange(400, dtype=np.int32)
    stamp = np.full(60, -7, dtype=np.int32)
    first_slots(stamp, flat, slots)
    ref = {}
    for k, p in enumerate(flat):
        ref.setdefault(int(p), k)
    assert all(stamp[p] == k for p, k in ref.items())
    assert np.all(stamp[50:] == -7)  # untouched
    # a permuted visit order with the same (index, slot) pairs gives the same minima
    perm = rng.permutation(400)
    stamp2 = np.zeros(60, dtype=np.int32)
    first_slots(stamp2, flat[perm], slots[perm])
    assert np.array_equal(stamp2[:50], stamp[:50])


def test_mser_finds_the_end_of_a_transient_and_fixed_windows_are_biased():
    """Synthetic theta(s): exponential relaxation (amplitude 0.06, time 4) plus AR(1) noise.
    MSER-5 cuts after the transient and its mean is within 3 SEM of the true plateau, while the
    mean over a fixed early window (s >= 3) is off by more than 5 of those SEMs (negative
    control of the window)."""
    rng = np.random.default_rng(4)
    n, plateau = 800, 0.443
    s = np.arange(n) * 0.1
    noise = np.zeros(n)
    e = rng.standard_normal(n) * 0.0015
    for i in range(1, n):
        noise[i] = 0.7 * noise[i - 1] + e[i]
    y = plateau + 0.06 * np.exp(-s / 4.0) + noise
    d = mser_truncation(y)
    assert 100 <= d <= 300  # 0.06 e^-(s/4) falls below the noise (0.002) near s ~ 14-19
    good, bad = steady_statistics([y[d:]]), steady_statistics([y[30:]])
    assert abs(good["mean"] - plateau) < 3 * good["sem"]
    assert abs(bad["mean"] - plateau) > 5 * good["sem"]
    assert mser_truncation(np.full(50, 2.0)) == 0


def test_tau_int_sem_is_calibrated_over_replicas():
    """The tau_int SEM of one AR(1) series matches the scatter of its mean over 200 series."""
    rng = np.random.default_rng(8)
    phi, n = 0.9, 600
    means, sems = [], []
    for _ in range(200):
        e = rng.standard_normal(n)
        x = np.zeros(n)
        for i in range(1, n):
            x[i] = phi * x[i - 1] + e[i]
        st = steady_statistics([x])
        means.append(st["mean"])
        sems.append(st["sem_tau"])
    assert np.median(sems) == pytest.approx(np.std(means), rel=0.2)
    assert integrated_autocorrelation_time([np.ones(10)]) == 1.0


def test_summary_reports_detected_window(tmp_path):
    """HD (0.9, 0) from theta = 1: the window starts after the relaxation of theta (MA theta
    0.47, e-folding ~ 2 in s), not at the requested s = 0; every steady entry has tau_int."""
    summ, df, _ = _free(tmp_path, "win", 0.9, beta=0.0, N=2000, s=20.0, every=0.25,
                        record=("theta", "a20"), batch_prob=0.1)
    w = summ["steady_window"]
    assert w["method"] == "MSER-5" and w["requested_from"] == 0.0
    # from theta = 1 the mean of theta is 0.76 over s < 2 and 0.53 over [2, 4) (N = 2000)
    assert w["s_from"] > 1.5 and w["discarded_records"] > 0 and isinstance(w["at_limit"], bool)
    assert set(w["per_observable"]) == {"theta", "a20"}
    for c in ("theta", "a20"):
        st = summ["steady"][c]
        assert st["tau_int"] >= 1.0 and st["n_records"] == len(df) - w["discarded_records"]
